// fehost/team.cpp — see team.hpp.
#include "fehost/team.hpp"

namespace fehost {

Team::Team(int n) {
  for (int t = 1; t < n; ++t) workers_.emplace_back([this, t] { work(t); });
}

Team::~Team() {
  {
    std::lock_guard<std::mutex> g(mu_);
    quit_ = true;
  }
  go_.notify_all();
  for (auto& w : workers_) w.join();
}

void Team::run(const std::function<void(int)>& f) {
  if (workers_.empty()) {
    f(0);
    return;
  }
  {
    std::lock_guard<std::mutex> g(mu_);
    job_ = &f;
    busy_ = (int)workers_.size();
    ++generation_;
  }
  go_.notify_all();
  f(0);
  std::unique_lock<std::mutex> g(mu_);
  done_.wait(g, [this] { return busy_ == 0; });
  job_ = nullptr;
}

void Team::work(int t) {
  long seen = 0;
  for (;;) {
    const std::function<void(int)>* job;
    {
      std::unique_lock<std::mutex> g(mu_);
      go_.wait(g, [&] { return quit_ || generation_ != seen; });
      if (quit_) return;
      seen = generation_;
      job = job_;
    }
    (*job)(t);
    {
      std::lock_guard<std::mutex> g(mu_);
      if (--busy_ == 0) done_.notify_one();
    }
  }
}

}  // namespace fehost

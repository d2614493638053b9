// fehost/team.hpp — a fixed team of threads for the element passes: run(f)
// calls f(0) on the caller and f(1) .. f(n-1) on the team's workers, and
// returns when all have returned.  One run at a time.
#pragma once
#include <condition_variable>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

namespace fehost {

class Team {
 public:
  explicit Team(int n);  // n >= 1 threads in all, the caller included
  ~Team();
  Team(const Team&) = delete;
  Team& operator=(const Team&) = delete;
  int size() const { return (int)workers_.size() + 1; }
  void run(const std::function<void(int)>& f);

 private:
  void work(int t);
  std::vector<std::thread> workers_;
  std::mutex mu_;
  std::condition_variable go_, done_;
  const std::function<void(int)>* job_ = nullptr;
  long generation_ = 0;
  int busy_ = 0;
  bool quit_ = false;
};

}  // namespace fehost

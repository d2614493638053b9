// fehost/deck.hpp — a parsed FEAP input deck (see fehost/README.md for the
// commands and record formats).  Node, element and material numbers are
// 1-based in the deck and 0-based in the arrays below.
#pragma once
#include <string>
#include <vector>

namespace fehost {

// One input record: the fields after splitting on commas and blanks.
struct Record {
  int line = 0;
  std::vector<std::string> f;
};

struct Material {
  int ma = 0;             // material number (1-based)
  int line = 0;           // line of the MATErial record
  int user = 0;           // USER n: element routine elmtNN
  int user_line = 0;
  std::vector<Record> data;  // the element's data records, read at isw = 1
  bool defined = false;
  std::vector<std::string> notes;  // comment records between MATErial and the end of its data
};

// The nodes of one BOUNdary block: the reactions of the dofs it restrains are
// summed in the outputs.
struct BoundaryGroup {
  std::string name;       // "BOUN@LINE"
  int line = 0;
  std::vector<int> nodes; // 0-based, sorted, unique
  std::vector<char> dofs; // ndf per entry of nodes: 1 = restrained by this block
  std::vector<std::string> notes;  // comment records inside the block
};

// A BATCh command; LOOP carries its body.
struct Command {
  std::string name;       // first four letters, lower case: "tang", "loop", ...
  std::string opt;        // second field (lower case), e.g. "all" in DISP,ALL
  double v[3] = {0, 0, 0};// numeric fields 3..5
  bool has_v[3] = {false, false, false};
  int line = 0;
  std::vector<Command> body;  // LOOP ... NEXT
};

// PROP table.  type 1: prop = a1 + a2 (t-tmin) + a3 sin(a4 (t-tmin) + a5)^k
// for tmin <= t <= tmax, else 0; type 2: piecewise linear (t, value) pairs.
struct PropTable {
  int number = 1;
  int type = 1;
  int k = 1;
  double tmin = 0, tmax = 1e20, a[5] = {0, 1, 0, 0, 0};
  std::vector<double> tt, vv;
  int line = 0;
  double eval(double t) const;
};

struct Deck {
  std::string file;       // name used in error messages
  std::string path;       // file path (empty for parse_deck_string)
  std::string title;
  std::vector<std::string> notes;  // comment records between the control record and the first command
  int numnp = 0, numel = 0, nummat = 0, ndm = 0, ndf = 0, nen = 0;
  std::vector<double> x;        // ndm * numnp
  std::vector<char> has_x;      // numnp
  std::vector<int> ix;          // nen * numel, 1-based nodes, 0 = unused slot
  std::vector<int> mat;         // numel, 1-based material numbers
  std::vector<int> elem_line;   // numel, line of the defining record
  std::vector<Material> mats;   // nummat
  std::vector<int> id;          // ndf * numnp, nonzero = prescribed
  std::vector<double> d0, f0;   // ndf * numnp, DISPlacement and FORCe values
  std::vector<double> pred;     // PREDictor: ndf * numnp, rates of the free dofs (empty if absent)
  std::vector<BoundaryGroup> groups;
  std::vector<double> nhist;    // NHIStory: nhist_n * numnp (empty if absent)
  int nhist_n = 0;
  std::vector<std::vector<Command>> batches;  // one per BATCh block
  std::vector<PropTable> props;
};

// The FEAP text of a deck: the one writer of the deck format, the inverse of
// parse_deck_string: parse_deck_string(format_deck(d), name) gives d back
// field by field (numbers in the shortest form that round-trips exactly,
// std::to_chars), and format_deck of that gives the same text.  Layout, one
// block per command, a blank record after each:
//   FEAP * * title / control record / "! note" per Deck::notes
//   MATErial,ma / USER,n / "! note" per Material::notes / data records (fields as stored)
//   COORdinates (nodes with has_x) / ELEMents (all, "e, 0, ma, ix(1..nen)")
//   BOUNdary per group ("! note" per group note, "n, 0, dofs") / DISPlacement, FORCe
//   (nodes with a non-zero value) / NHIStory (if nhist_n > 0) / END
//   BATCh per batch (commands, LOOP bodies indented, NEXT) / END / the PROP
//   records of that batch's PROP commands, in order / STOP
// What it cannot represent throws std::invalid_argument: a restrained dof (id)
// that no group restrains or vice versa (negative BOUN flags), more or fewer
// PropTables than PROP commands, a note with a line break, a data field with a
// separator (blank, comma, '!') or a data record without fields.  Command
// values v[i] are written when has_v[i]; names and options as stored (lower
// case, as the parser stores them).
std::string format_deck(const Deck& d);

// A number as format_deck writes it: the shortest text that reads back to the
// same double (std::to_chars).  For data records built in memory.
std::string format_number(double v);

// Set every line number a Deck stores (Material::line, user_line, data record
// lines, elem_line, BoundaryGroup::line and name "BOUN@LINE", Command::line,
// PropTable::line) to the line format_deck(d) puts it on, so that the messages
// of fehost::solve(d) ("FILE:LINE: ...") for a deck built in memory point at
// the lines of its formatted text.  Costs a pass over the deck, no text.
void assign_deck_lines(Deck& d);

// The first difference between two decks, field by field, as "what: a vs b"
// ("" if there is none): numbers compared bit for bit, line numbers (and the
// "BOUN@LINE" group names) only when `lines`; Deck::file and path are not
// compared.  For tests and tools (format_deck's round trip).
std::string deck_difference(const Deck& a, const Deck& b, bool lines);

}  // namespace fehost

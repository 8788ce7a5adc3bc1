// One keyword/value parser for the plugin fix styles, in the LAMMPS manner:
// a fix declares its keywords (type, allowed range or words, destination
// field) and calls parse() once in its constructor. Every bad entry ends
// in error->all with a message naming the fix style, the keyword, the value
// and what is allowed, so a typo in a long input script can be found from
// the message alone. It runs only at construction: no per-step cost.
#ifndef GF_ARGS_H
#define GF_ARGS_H

#include <functional>
#include <initializer_list>
#include <string>
#include <vector>

namespace LAMMPS_NS {
class Error;
}

namespace gfPlugins {

// Allowed interval of a number; open or closed at each end.
struct Range {
  double lo, hi;
  bool loOpen, hiOpen;
  static Range any();
  static Range atLeast(double lo); // [lo, inf)
  static Range above(double lo);   // (lo, inf)
  bool contains(double v) const;
  std::string describe() const; // e.g. ">= 0", "> 0"
};

class ArgParser {
public:
  ArgParser(LAMMPS_NS::Error *error, const char *style);

  // Declarations; each returns *this so that modifiers can follow.
  ArgParser &real(const char *kw, double &dst, Range r = Range::any());
  ArgParser &integer(const char *kw, int &dst, Range r = Range::any());
  ArgParser &yesNo(const char *kw, bool &dst);
  // one word of a set; dst is its index in words
  ArgParser &word(const char *kw, int &dst,
                  std::initializer_list<const char *> words);
  ArgParser &text(const char *kw, std::string &dst);
  // n real numbers; unit: normalised, so a zero vector is refused
  ArgParser &reals(const char *kw, double *dst, int n, bool unit = false);
  // a word of a set, then a real number ('plane z 0.0014'): word gets the
  // index of the word in words, dst the number (range r)
  ArgParser &wordReal(const char *kw, int &word,
                      std::initializer_list<const char *> words, double &dst,
                      Range r = Range::any());

  // Modifiers of the last declaration.
  ArgParser &required();
  // one word accepted instead of the number(s) ('kn pair', 'g gravity',
  // 'axis x'); choice gets the index of the word, or -1 for numbers
  ArgParser &orWord(std::initializer_list<const char *> words, int &choice);
  ArgParser &orWord(const char *word, bool &chosen);
  // a fixed word that must precede the numbers ('wall plane ...')
  ArgParser &after(const char *word);
  // may be given several times; each occurrence is handed to fn
  ArgParser &each(std::function<void(const double *)> fn);
  // unit or meaning, shown in messages ("m", "N/m", "steps", ...)
  ArgParser &info(const char *text);

  // Parses arg[first..narg-1]; errors do not return.
  void parse(int narg, char **arg, int first = 3);

  bool given(const char *kw) const;
  // Consistency between keywords, checked by the fix after parse():
  // "<context> needs keyword(s) 'a', 'b'" unless all are given
  void needs(const std::string &context,
             std::initializer_list<const char *> kws) const;
  // "<context> does not take keyword(s) 'a'" if any is given
  void excludes(const std::string &context,
                std::initializer_list<const char *> kws) const;
  [[noreturn]] void fail(const std::string &what) const;

private:
  enum Kind { REAL, INT, YESNO, WORD, TEXT, REALS, WORDREAL };
  struct Entry {
    std::string kw;
    Kind kind;
    double *dreal = nullptr;
    int *dint = nullptr;
    bool *dbool = nullptr;
    std::string *dtext = nullptr;
    int n = 1;
    bool unit = false;
    Range range = Range::any();
    std::vector<std::string> words; // WORD values, or orWord alternatives
    int *choice = nullptr;
    bool *chosen = nullptr;
    std::string prefix;
    std::function<void(const double *)> each;
    std::string info;
    bool required = false;
    int count = 0;
  };
  Entry &last();
  Entry &add(const char *kw, Kind kind);
  const Entry *find(const char *kw) const;
  std::string expects(const Entry &e) const;
  std::string prefix() const;
  double number(const Entry &e, const char *text) const;
  int parseEntry(Entry &e, int narg, char **arg, int i);

  LAMMPS_NS::Error *error_;
  std::string style_;
  std::vector<Entry> entries_;
};

} // namespace gfPlugins

#endif

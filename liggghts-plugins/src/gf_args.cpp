#include "gf_args.h"

#include "error.h"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <limits>

namespace gfPlugins {

namespace {

std::string fmt(double v) {
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%g", v);
  return buf;
}

std::string quotedList(const std::vector<std::string> &words, const char *sep) {
  std::string s;
  for (size_t k = 0; k < words.size(); ++k) {
    if (k > 0)
      s += (k + 1 == words.size()) ? sep : ", ";
    s += "'" + words[k] + "'";
  }
  return s;
}

int indexOf(const std::vector<std::string> &words, const char *w) {
  for (size_t k = 0; k < words.size(); ++k)
    if (words[k] == w)
      return static_cast<int>(k);
  return -1;
}

} // namespace

Range Range::any() {
  const double inf = std::numeric_limits<double>::infinity();
  return Range{-inf, inf, true, true};
}

Range Range::atLeast(double lo) {
  return Range{lo, std::numeric_limits<double>::infinity(), false, true};
}

Range Range::above(double lo) {
  return Range{lo, std::numeric_limits<double>::infinity(), true, true};
}

bool Range::contains(double v) const {
  return (loOpen ? v > lo : v >= lo) && (hiOpen ? v < hi : v <= hi);
}

std::string Range::describe() const {
  std::string s;
  if (std::isfinite(lo))
    s += (loOpen ? "> " : ">= ") + fmt(lo);
  if (std::isfinite(hi))
    s += (s.empty() ? "" : " and ") + std::string(hiOpen ? "< " : "<= ") +
         fmt(hi);
  return s;
}

ArgParser::ArgParser(LAMMPS_NS::Error *error, const char *style)
    : error_(error), style_(style) {}

ArgParser::Entry &ArgParser::last() { return entries_.back(); }

ArgParser::Entry &ArgParser::add(const char *kw, Kind kind) {
  entries_.push_back(Entry());
  entries_.back().kw = kw;
  entries_.back().kind = kind;
  return entries_.back();
}

ArgParser &ArgParser::real(const char *kw, double &dst, Range r) {
  Entry &e = add(kw, REAL);
  e.dreal = &dst;
  e.range = r;
  return *this;
}

ArgParser &ArgParser::integer(const char *kw, int &dst, Range r) {
  Entry &e = add(kw, INT);
  e.dint = &dst;
  e.range = r;
  return *this;
}

ArgParser &ArgParser::yesNo(const char *kw, bool &dst) {
  Entry &e = add(kw, YESNO);
  e.dbool = &dst;
  return *this;
}

ArgParser &ArgParser::word(const char *kw, int &dst,
                           std::initializer_list<const char *> words) {
  Entry &e = add(kw, WORD);
  e.dint = &dst;
  e.words.assign(words.begin(), words.end());
  return *this;
}

ArgParser &ArgParser::text(const char *kw, std::string &dst) {
  Entry &e = add(kw, TEXT);
  e.dtext = &dst;
  return *this;
}

ArgParser &ArgParser::reals(const char *kw, double *dst, int n, bool unit) {
  Entry &e = add(kw, REALS);
  e.dreal = dst;
  e.n = n;
  e.unit = unit;
  return *this;
}

ArgParser &ArgParser::wordReal(const char *kw, int &word,
                               std::initializer_list<const char *> words,
                               double &dst, Range r) {
  Entry &e = add(kw, WORDREAL);
  e.dint = &word;
  e.dreal = &dst;
  e.range = r;
  e.words.assign(words.begin(), words.end());
  return *this;
}

ArgParser &ArgParser::required() {
  last().required = true;
  return *this;
}

ArgParser &ArgParser::orWord(std::initializer_list<const char *> words,
                             int &choice) {
  last().words.assign(words.begin(), words.end());
  last().choice = &choice;
  return *this;
}

ArgParser &ArgParser::orWord(const char *word, bool &chosen) {
  last().words.assign(1, word);
  last().chosen = &chosen;
  return *this;
}

ArgParser &ArgParser::after(const char *word) {
  last().prefix = word;
  return *this;
}

ArgParser &ArgParser::each(std::function<void(const double *)> fn) {
  last().each = fn;
  return *this;
}

ArgParser &ArgParser::info(const char *text) {
  last().info = text;
  return *this;
}

std::string ArgParser::prefix() const {
  return "Illegal fix " + style_ + " command: ";
}

void ArgParser::fail(const std::string &what) const {
  error_->all(FLERR, (prefix() + what).c_str());
  std::abort(); // error->all does not return; this keeps [[noreturn]] true
}

std::string ArgParser::expects(const Entry &e) const {
  std::string s;
  const std::string range = e.range.describe();
  switch (e.kind) {
  case REAL:
    s = "a real number";
    break;
  case INT:
    s = "an integer";
    break;
  case YESNO:
    return "'yes' or 'no'";
  case WORD:
    return "one of " + quotedList(e.words, ", ");
  case TEXT:
    return e.info.empty() ? "a word" : e.info;
  case WORDREAL:
    return "one of " + quotedList(e.words, ", ") + " and a real number" +
           (e.info.empty() ? "" : " (" + e.info + ")");
  case REALS:
    s = (e.prefix.empty() ? "" : "'" + e.prefix + "' and ") +
        std::to_string(e.n) + " real numbers" + (e.unit ? ", not all 0" : "");
    break;
  }
  if (!range.empty())
    s += " " + range;
  if (!e.info.empty())
    s += " (" + e.info + ")";
  if (!e.words.empty())
    s += " or " + quotedList(e.words, " or ");
  return s;
}

double ArgParser::number(const Entry &e, const char *text) const {
  char *end = nullptr;
  errno = 0;
  double v;
  if (e.kind == INT) {
    const long l = std::strtol(text, &end, 10);
    v = static_cast<double>(l);
    if (l < std::numeric_limits<int>::min() ||
        l > std::numeric_limits<int>::max())
      errno = ERANGE;
  } else {
    v = std::strtod(text, &end);
  }
  if (end == text || *end != '\0' || errno != 0 || !std::isfinite(v))
    fail("keyword '" + e.kw + "' expects " + expects(e) + ", got '" + text +
         "'");
  if (!e.range.contains(v))
    fail("keyword '" + e.kw + "' got " + text + "; allowed range is " +
         e.range.describe() + (e.info.empty() ? "" : " (" + e.info + ")"));
  return v;
}

int ArgParser::parseEntry(Entry &e, int narg, char **arg, int i) {
  const int avail = narg - i - 1;
  const char *v = avail > 0 ? arg[i + 1] : "";
  if (avail > 0 && !e.words.empty() && e.kind != WORD && e.kind != WORDREAL) {
    const int w = indexOf(e.words, v);
    if (w >= 0) {
      if (e.choice)
        *e.choice = w;
      if (e.chosen)
        *e.chosen = true;
      return 2;
    }
  }
  const int nvals = (e.kind == REALS ? e.n : (e.kind == WORDREAL ? 2 : 1)) +
                    (e.prefix.empty() ? 0 : 1);
  if (avail < nvals)
    fail("keyword '" + e.kw + "' needs " + expects(e) + "; got " +
         std::to_string(avail) + " value(s)");
  if (e.choice)
    *e.choice = -1;
  if (e.chosen)
    *e.chosen = false;
  switch (e.kind) {
  case REAL:
    *e.dreal = number(e, v);
    break;
  case INT:
    *e.dint = static_cast<int>(number(e, v));
    break;
  case YESNO:
    if (std::strcmp(v, "yes") != 0 && std::strcmp(v, "no") != 0)
      fail("keyword '" + e.kw + "' got '" + v +
           "'; allowed values are 'yes', 'no'");
    *e.dbool = std::strcmp(v, "yes") == 0;
    break;
  case WORD: {
    const int w = indexOf(e.words, v);
    if (w < 0)
      fail("keyword '" + e.kw + "' got '" + v + "'; allowed values are " +
           quotedList(e.words, ", "));
    *e.dint = w;
    break;
  }
  case TEXT:
    *e.dtext = v;
    break;
  case WORDREAL: {
    const int w = indexOf(e.words, v);
    if (w < 0)
      fail("keyword '" + e.kw + "' got '" + v + "'; allowed values are " +
           quotedList(e.words, ", ") + ", followed by a real number");
    *e.dint = w;
    *e.dreal = number(e, arg[i + 2]);
    break;
  }
  case REALS: {
    int k0 = i + 1;
    if (!e.prefix.empty()) {
      if (e.prefix != v)
        fail("keyword '" + e.kw + "' got '" + v + "'; allowed value is '" +
             e.prefix + "', it takes " + expects(e));
      ++k0;
    }
    std::vector<double> vals(e.n);
    double len2 = 0.0;
    for (int d = 0; d < e.n; ++d) {
      vals[d] = number(e, arg[k0 + d]);
      len2 += vals[d] * vals[d];
    }
    if (e.unit) {
      if (len2 <= 0.0)
        fail("keyword '" + e.kw + "' needs a non-zero vector, got all 0");
      for (double &c : vals)
        c /= std::sqrt(len2);
    }
    if (e.dreal)
      std::copy(vals.begin(), vals.end(), e.dreal);
    if (e.each)
      e.each(vals.data());
    break;
  }
  }
  return 1 + nvals;
}

void ArgParser::parse(int narg, char **arg, int first) {
  for (int i = first; i < narg;) {
    Entry *e = nullptr;
    for (Entry &c : entries_)
      if (c.kw == arg[i])
        e = &c;
    if (!e) {
      std::string all;
      for (const Entry &c : entries_)
        all += (all.empty() ? "" : ", ") + c.kw;
      fail(std::string("unknown keyword '") + arg[i] +
           "'; allowed keywords are " + all);
    }
    i += parseEntry(*e, narg, arg, i);
    ++e->count;
  }
  for (const Entry &e : entries_)
    if (e.required && e.count == 0)
      fail("keyword '" + e.kw + "' is missing; it takes " + expects(e));
}

const ArgParser::Entry *ArgParser::find(const char *kw) const {
  for (const Entry &e : entries_)
    if (e.kw == kw)
      return &e;
  return nullptr;
}

bool ArgParser::given(const char *kw) const {
  const Entry *e = find(kw);
  return e && e->count > 0;
}

void ArgParser::needs(const std::string &context,
                      std::initializer_list<const char *> kws) const {
  std::vector<std::string> missing;
  for (const char *k : kws)
    if (!given(k))
      missing.push_back(k);
  if (!missing.empty())
    fail(context + " needs keyword" + (missing.size() > 1 ? "s " : " ") +
         quotedList(missing, " and "));
}

void ArgParser::excludes(const std::string &context,
                         std::initializer_list<const char *> kws) const {
  std::vector<std::string> extra;
  for (const char *k : kws)
    if (given(k))
      extra.push_back(k);
  if (!extra.empty())
    fail(context + " does not take keyword" + (extra.size() > 1 ? "s " : " ") +
         quotedList(extra, ", "));
}

} // namespace gfPlugins

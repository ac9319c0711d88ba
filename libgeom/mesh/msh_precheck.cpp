#include "libgeom/mesh/msh_precheck.hpp"

#include <charconv>
#include <cmath>
#include <fstream>
#include <iterator>
#include <limits>
#include <set>
#include <stdexcept>
#include <string_view>
#include <utility>
#include <vector>

namespace gisim::geom {

namespace {

// Node counts of the element types a gisim mesh can hold (Gmsh's numbering); any other type
// has a node count this check cannot know.
int nodes_of_type(long long type) {
  switch (type) {
    case 15:
      return 1;  // point
    case 1:
      return 2;  // line
    case 2:
      return 3;  // triangle
    case 3:
      return 4;  // quadrangle
    case 4:
      return 4;  // tetrahedron
    case 5:
      return 8;  // hexahedron
    case 6:
      return 6;  // prism
    case 7:
      return 5;  // pyramid
    case 8:
      return 3;  // second-order line
    case 9:
      return 6;  // second-order triangle
    case 11:
      return 10;  // second-order tetrahedron
    default:
      return 0;
  }
}

class Reader {
 public:
  Reader(std::string path, std::string text) : path_(std::move(path)), text_(std::move(text)) {}

  [[noreturn]] void fail(long line, const std::string& what) const {
    throw std::runtime_error(path_ + ": line " + std::to_string(line) + ": " + what);
  }

  bool at_end() {
    skip_space();
    return pos_ >= text_.size();
  }
  long line() const { return line_; }
  std::size_t remaining() const { return text_.size() - pos_; }

  // The next whitespace-separated token; its line is token_line().
  std::string_view token(const char* expected) {
    skip_space();
    if (pos_ >= text_.size()) fail(line_, std::string("file ends where ") + expected + " was expected");
    token_line_ = line_;
    const std::size_t start = pos_;
    at_line_start_ = start == 0 || text_[start - 1] == '\n';
    while (pos_ < text_.size() && !is_space(text_[pos_])) ++pos_;
    return std::string_view(text_).substr(start, pos_ - start);
  }
  long token_line() const { return token_line_; }

  // Gmsh reads section markers, the format line and physical names a line at a time (the rest
  // with fscanf): there, what the line holds must be all it holds.
  void end_of_line(const std::string& what) {
    const std::string_view rest = rest_of_line();
    if (!rest.empty()) fail(token_line_, "'" + std::string(rest) + "' after " + what + " (nothing else on its line)");
  }
  std::string_view marker(const char* expected) {
    const std::string_view t = token(expected);
    alone_on_line(t);
    return t;
  }
  void alone_on_line(std::string_view marker) {
    if (!at_line_start_)
      fail(token_line_, "section marker " + std::string(marker) + " does not start its line (markers start a line)");
    end_of_line(std::string(marker));
  }

  // What is left of the current line, trimmed.
  std::string_view rest_of_line() {
    while (pos_ < text_.size() && (text_[pos_] == ' ' || text_[pos_] == '\t')) ++pos_;
    const std::size_t start = pos_;
    while (pos_ < text_.size() && text_[pos_] != '\n') ++pos_;
    std::size_t end = pos_;
    while (end > start && is_space(text_[end - 1])) --end;
    return std::string_view(text_).substr(start, end - start);
  }

  long long integer(const char* what, long long lo, long long hi) {
    const std::string_view t = token(what);
    long long v = 0;
    const auto [p, ec] = std::from_chars(t.data(), t.data() + t.size(), v);
    if (ec != std::errc() || p != t.data() + t.size())
      fail(token_line_, std::string(what) + " '" + std::string(t) + "' is not an integer");
    if (v < lo || v > hi)
      fail(token_line_, std::string(what) + " " + std::string(t) + " is out of range (" + std::to_string(lo) + ".." +
                            std::to_string(hi) + " allowed)");
    return v;
  }

  // A count of items that each take at least one byte of what is left of the file.
  long long count(const char* what) {
    const long long limit = static_cast<long long>(remaining());
    const long long v = integer(what, 0, std::numeric_limits<long long>::max());
    if (v > limit)
      fail(token_line_, std::string(what) + " " + std::to_string(v) +
                            " is more than the rest of the file can hold (at most " + std::to_string(limit) + ")");
    return v;
  }

  double real(const char* what) {
    const std::string_view t = token(what);
    double v = 0;
    const auto [p, ec] = std::from_chars(t.data(), t.data() + t.size(), v);
    if (ec != std::errc() || p != t.data() + t.size())
      fail(token_line_, std::string(what) + " '" + std::string(t) + "' is not a number");
    if (!std::isfinite(v)) fail(token_line_, std::string(what) + " " + std::string(t) + " is not finite");
    return v;
  }

  void expect(std::string_view expected) {
    const std::string_view t = token(std::string(expected).c_str());
    if (t != expected)
      fail(token_line_, "'" + std::string(t) + "' where " + std::string(expected) +
                            " was expected (the section's counts must match its contents)");
    alone_on_line(t);
  }

 private:
  static bool is_space(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\n' || c == '\f' || c == '\v'; }
  void skip_space() {
    while (pos_ < text_.size() && is_space(text_[pos_])) {
      if (text_[pos_] == '\n') ++line_;
      ++pos_;
    }
  }

  std::string path_, text_;
  std::size_t pos_ = 0;
  long line_ = 1, token_line_ = 1;
  bool at_line_start_ = true;
};

// Node tags present, as a bitmap indexed by tag (tags are bounded by the file size).
class TagSet {
 public:
  bool insert(long long tag) {
    if (static_cast<std::size_t>(tag) >= seen_.size()) seen_.resize(static_cast<std::size_t>(tag) + 1, false);
    if (seen_[static_cast<std::size_t>(tag)]) return false;
    seen_[static_cast<std::size_t>(tag)] = true;
    return true;
  }
  bool contains(long long tag) const { return static_cast<std::size_t>(tag) < seen_.size() && seen_[tag]; }

 private:
  std::vector<bool> seen_;
};

class Checker {
 public:
  Checker(Reader& r) : r_(r), max_tag_(static_cast<long long>(r.remaining())) {}

  void run() {
    const std::string_view first = r_.marker("$MeshFormat");
    if (first != "$MeshFormat") r_.fail(r_.token_line(), "the file does not start with $MeshFormat (a Gmsh .msh file)");
    mesh_format();
    std::set<std::string> done{"$MeshFormat"};
    while (!r_.at_end()) {
      const std::string section(r_.marker("a section"));
      const long line = r_.token_line();
      if (done.count(section)) r_.fail(line, section + " appears twice (each section once)");
      if (section == "$PhysicalNames") {
        physical_names();
      } else if (section == "$Entities" && v41_) {
        entities();
      } else if (section == "$Nodes") {
        v41_ ? nodes41() : nodes22();
      } else if (section == "$Elements") {
        if (!done.count("$Nodes")) r_.fail(line, "$Elements before $Nodes ($Nodes first)");
        v41_ ? elements41() : elements22();
      } else {
        r_.fail(line,
                "'" + section + "' where a section was expected (" +
                    (v41_ ? "$PhysicalNames, $Entities, $Nodes, $Elements" : "$PhysicalNames, $Nodes, $Elements") +
                    " allowed)");
      }
      done.insert(section);
    }
  }

 private:
  void mesh_format() {
    const std::string_view version = r_.token("the format version");
    if (version == "4.1") {
      v41_ = true;
    } else if (version != "2.2") {
      r_.fail(r_.token_line(), "MSH version " + std::string(version) + " (ASCII MSH 4.1 or 2.2 allowed)");
    }
    if (r_.integer("the file type", 0, 1) != 0)
      r_.fail(r_.token_line(), "a binary .msh file (ASCII MSH 4.1 or 2.2 allowed)");
    if (r_.integer("the data size", 8, 8) != 8) r_.fail(r_.token_line(), "data size (8 allowed)");
    r_.end_of_line("the format version, file type and data size");
    r_.expect("$EndMeshFormat");
  }

  void physical_names() {
    const long long n = r_.count("the physical name count");
    r_.end_of_line("the physical name count");
    for (long long i = 0; i < n; ++i) {
      r_.integer("the physical dimension", 0, 3);
      const long long line = r_.token_line();
      r_.integer("the physical tag", 1, kMaxInt);
      if (r_.token_line() != line)
        r_.fail(line, "a physical name's dimension, tag and name are on different lines (one line each)");
      const std::string_view name = r_.rest_of_line();
      if (name.size() < 2 || name.front() != '"' || name.back() != '"')
        r_.fail(r_.token_line(), "physical name " + std::string(name) + " is not a quoted name");
    }
    r_.expect("$EndPhysicalNames");
  }

  void entities() {
    long long n[4];
    for (int d = 0; d < 4; ++d) n[d] = r_.count("the entity count");
    for (int d = 0; d < 4; ++d)
      for (long long i = 0; i < n[d]; ++i) {
        const long long tag = r_.integer("the entity tag", 1, kMaxInt);
        if (!entities_.insert({d, tag}).second)
          r_.fail(r_.token_line(), "entity (" + std::to_string(d) + ", " + std::to_string(tag) + ") is declared twice");
        for (int k = 0; k < (d == 0 ? 3 : 6); ++k) r_.real("an entity coordinate");
        const long long physicals = r_.count("the physical tag count");
        for (long long p = 0; p < physicals; ++p) r_.integer("a physical tag", -kMaxInt, kMaxInt);
        if (d == 0) continue;
        const long long bounding = r_.count("the bounding entity count");
        for (long long b = 0; b < bounding; ++b) {
          const long long t = r_.integer("a bounding entity tag", -kMaxInt, kMaxInt);
          if (!entities_.count({d - 1, t < 0 ? -t : t}))
            r_.fail(r_.token_line(), "bounding entity (" + std::to_string(d - 1) + ", " + std::to_string(t) +
                                         ") is not declared before it (entities of lower dimension first)");
        }
      }
    r_.expect("$EndEntities");
  }

  void block_entity(long long dim, long long tag) {
    if (!entities_.empty() && !entities_.count({static_cast<int>(dim), tag}))
      r_.fail(r_.token_line(), "entity (" + std::to_string(dim) + ", " + std::to_string(tag) +
                                   ") is not in $Entities (declared entities only)");
  }

  void nodes41() {
    const long long blocks = r_.count("the node block count");
    const long long total = r_.count("the node count");
    const long long min_tag = r_.integer("the smallest node tag", total == 0 ? 0 : 1, max_tag_);
    const long long max_tag = r_.integer("the largest node tag", total == 0 ? 0 : min_tag, max_tag_);
    long long read = 0;
    for (long long b = 0; b < blocks; ++b) {
      const long long dim = r_.integer("the node block's entity dimension", 0, 3);
      const long long tag = r_.integer("the node block's entity tag", 1, kMaxInt);
      block_entity(dim, tag);
      const long long parametric = r_.integer("the parametric flag", 0, 1);
      const long long n = r_.count("the node block's node count");
      if (n > total - read)
        r_.fail(r_.token_line(), "node blocks hold more than the declared " + std::to_string(total) + " nodes");
      read += n;
      for (long long i = 0; i < n; ++i) {
        const long long t = r_.integer("the node tag", min_tag, max_tag);
        if (!nodes_.insert(t)) r_.fail(r_.token_line(), "node tag " + std::to_string(t) + " appears twice");
      }
      const long long values = 3 + (parametric ? dim : 0);
      for (long long i = 0; i < n * values; ++i) r_.real("a node coordinate");
    }
    if (read != total)
      r_.fail(r_.line(),
              "node blocks hold " + std::to_string(read) + " nodes, not the declared " + std::to_string(total));
    r_.expect("$EndNodes");
  }

  void nodes22() {
    const long long n = r_.count("the node count");
    for (long long i = 0; i < n; ++i) {
      const long long t = r_.integer("the node tag", 1, max_tag_);
      if (!nodes_.insert(t)) r_.fail(r_.token_line(), "node tag " + std::to_string(t) + " appears twice");
      for (int k = 0; k < 3; ++k) r_.real("a node coordinate");
    }
    r_.expect("$EndNodes");
  }

  void element_nodes(long long type, long long element) {
    const int n = nodes_of_type(type);
    for (int k = 0; k < n; ++k) {
      const long long t = r_.integer("an element's node tag", 1, max_tag_);
      if (!nodes_.contains(t))
        r_.fail(r_.token_line(), "element " + std::to_string(element) + " names node " + std::to_string(t) +
                                     ", which is not in $Nodes (nodes of $Nodes only)");
    }
  }

  long long element_type() {
    const long long type = r_.integer("the element type", 1, kMaxInt);
    if (nodes_of_type(type) == 0)
      r_.fail(r_.token_line(), "element type " + std::to_string(type) + " (types 1-9, 11, 15 allowed)");
    return type;
  }

  void elements41() {
    const long long blocks = r_.count("the element block count");
    const long long total = r_.count("the element count");
    const long long min_tag = r_.integer("the smallest element tag", total == 0 ? 0 : 1, max_tag_);
    const long long max_tag = r_.integer("the largest element tag", total == 0 ? 0 : min_tag, max_tag_);
    long long read = 0;
    for (long long b = 0; b < blocks; ++b) {
      const long long dim = r_.integer("the element block's entity dimension", 0, 3);
      const long long tag = r_.integer("the element block's entity tag", 1, kMaxInt);
      block_entity(dim, tag);
      const long long type = element_type();
      const long long n = r_.count("the element block's element count");
      if (n > total - read)
        r_.fail(r_.token_line(), "element blocks hold more than the declared " + std::to_string(total) + " elements");
      read += n;
      for (long long i = 0; i < n; ++i) element_nodes(type, r_.integer("the element tag", min_tag, max_tag));
    }
    if (read != total)
      r_.fail(r_.line(),
              "element blocks hold " + std::to_string(read) + " elements, not the declared " + std::to_string(total));
    r_.expect("$EndElements");
  }

  void elements22() {
    const long long n = r_.count("the element count");
    for (long long i = 0; i < n; ++i) {
      const long long element = r_.integer("the element tag", 1, max_tag_);
      const long long type = element_type();
      const long long tags = r_.count("the element's tag count");
      for (long long k = 0; k < tags; ++k) r_.integer("an element tag", -kMaxInt, kMaxInt);
      element_nodes(type, element);
    }
    r_.expect("$EndElements");
  }

  static constexpr long long kMaxInt = 2147483647;
  Reader& r_;
  long long max_tag_;
  bool v41_ = false;
  std::set<std::pair<int, long long>> entities_;
  TagSet nodes_;
};

}  // namespace

void precheck_msh(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(path + ": cannot open the mesh file");
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (in.bad()) throw std::runtime_error(path + ": read failed");
  Reader reader(path, std::move(text));
  Checker(reader).run();
}

}  // namespace gisim::geom

#include "campaign/index_line.hpp"

#include <charconv>
#include <cstdlib>

#include <fmt/format.h>

namespace jamflow::campaign {

namespace {

/// A cursor over one line; every read returns false on anything unexpected.
struct Cursor {
  std::string_view s;
  std::size_t i = 0;

  bool expect(char c) {
    if (i < s.size() && s[i] == c) return ++i, true;
    return false;
  }
  bool string(std::string& out) {
    if (!expect('"')) return false;
    out.clear();
    while (i < s.size() && s[i] != '"') {
      if (s[i] == '\\') {
        if (++i >= s.size()) return false;
        switch (s[i]) {
          case '"': out += '"'; break;
          case '\\': out += '\\'; break;
          case '/': out += '/'; break;
          case 'n': out += '\n'; break;
          case 't': out += '\t'; break;
          case 'r': out += '\r'; break;
          case 'b': out += '\b'; break;
          case 'f': out += '\f'; break;
          default: return false;  // \u escapes: not in what we write for ids and reasons; re-inspect
        }
        ++i;
      } else {
        out += s[i++];
      }
    }
    return expect('"');
  }
  bool integer(std::int64_t& v) {
    const auto r = std::from_chars(s.data() + i, s.data() + s.size(), v);
    if (r.ec != std::errc()) return false;
    i = static_cast<std::size_t>(r.ptr - s.data());
    return true;
  }
  bool boolean(bool& b) {
    if (s.substr(i, 4) == "true") return i += 4, b = true, true;
    if (s.substr(i, 5) == "false") return i += 5, b = false, true;
    return false;
  }
  /// The raw text of a balanced [...] (no brackets inside strings in what we write).
  bool raw_array(std::string& out) {
    const std::size_t start = i;
    if (!expect('[')) return false;
    bool in_string = false;
    for (; i < s.size(); ++i) {
      if (in_string) {
        if (s[i] == '\\') ++i;
        else if (s[i] == '"') in_string = false;
      } else if (s[i] == '"') {
        in_string = true;
      } else if (s[i] == ']') {
        ++i;
        out.assign(s.substr(start, i - start));
        return true;
      }
    }
    return false;
  }
};

RunState state_named(const std::string& s, bool& ok) {
  for (auto st : {RunState::planned, RunState::running, RunState::done, RunState::failed, RunState::corrupt,
                  RunState::stale})
    if (to_string(st) == s) return st;
  ok = false;
  return RunState::corrupt;
}

}  // namespace

std::string index_line(const IndexEntry& e) {
  return fmt::format("[{},{},\"{}\",{},{},{},[{},{},{},{}],{}]", nlohmann::json(e.id).dump(),
                     nlohmann::json(e.campaign).dump(), to_string(e.state), nlohmann::json(e.reason).dump(),
                     nlohmann::json(e.engine).dump(), e.has_checkpoint, e.stamp.summary_mtime_ns, e.stamp.result_size,
                     e.stamp.failure_mtime_ns, e.stamp.params_size, e.label.empty() ? "[]" : e.label);
}

std::optional<IndexEntry> parse_index_line(std::string_view line) {
  Cursor c{line};
  IndexEntry e;
  std::string state;
  bool ok = c.expect('[') && c.string(e.id) && c.expect(',') && c.string(e.campaign) && c.expect(',') &&
            c.string(state) && c.expect(',') && c.string(e.reason) && c.expect(',') && c.string(e.engine) &&
            c.expect(',') && c.boolean(e.has_checkpoint) && c.expect(',') && c.expect('[') &&
            c.integer(e.stamp.summary_mtime_ns) && c.expect(',') && c.integer(e.stamp.result_size) && c.expect(',') &&
            c.integer(e.stamp.failure_mtime_ns) && c.expect(',') && c.integer(e.stamp.params_size) && c.expect(']') &&
            c.expect(',') && c.raw_array(e.label) && c.expect(']') && c.i == line.size();
  if (!ok || e.id.empty()) return std::nullopt;
  e.state = state_named(state, ok);
  if (!ok) return std::nullopt;
  return e;
}

std::array<std::string, 6> label_cells(const std::string& label) {
  std::array<std::string, 6> cells;
  cells.fill("-");
  std::size_t k = 0, i = 1;
  while (i < label.size() && k < cells.size()) {
    std::size_t end = i;
    if (label[i] == '"') {
      end = label.find('"', i + 1);
      if (end == std::string::npos) break;
      cells[k] = label.substr(i + 1, end - i - 1);
      end = label.find_first_of(",]", end);
    } else {
      end = label.find_first_of(",]", i);
      if (end == std::string::npos) break;
      const std::string tok = label.substr(i, end - i);
      if (tok != "null")  // null stays "-"
        cells[k] = tok.find_first_of(".eE") != std::string::npos ? fmt::format("{:.6g}", std::strtod(tok.c_str(), nullptr)) : tok;
    }
    ++k;
    i = end + 1;
  }
  return cells;
}

}  // namespace jamflow::campaign

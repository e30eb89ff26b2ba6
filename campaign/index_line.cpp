#include "campaign/index_line.hpp"

#include <algorithm>
#include <charconv>
#include <cstdlib>
#include <iterator>
#include <utility>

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
  /// The raw content of a string (escapes left in; `escaped` set when there are any).
  bool view(std::string_view& out, bool& escaped) {
    if (!expect('"')) return false;
    const std::size_t start = i;
    while (i < s.size() && s[i] != '"') {
      if (s[i] == '\\') escaped = true, ++i;
      ++i;
    }
    if (i >= s.size()) return false;
    out = s.substr(start, i - start);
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
  bool raw_array(std::string_view& out) {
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
        out = s.substr(start, i - start);
        return true;
      }
    }
    return false;
  }
};

RunState state_named(std::string_view s, bool& ok) {
  // Compared as views: to_string() would build six strings per line.
  static constexpr std::pair<std::string_view, RunState> names[] = {
      {"done", RunState::done},       {"planned", RunState::planned}, {"running", RunState::running},
      {"failed", RunState::failed},   {"corrupt", RunState::corrupt}, {"stale", RunState::stale}};
  for (const auto& [name, st] : names)
    if (name == s) return st;
  ok = false;
  return RunState::corrupt;
}

/// The text of a string's raw content: as it is, or through the JSON unescaping of Cursor.
bool text_of(std::string_view raw, bool escaped, std::string& out) {
  if (!escaped) return out.assign(raw), true;
  const std::string quoted = '"' + std::string(raw) + '"';
  Cursor c{quoted};
  return c.string(out) && c.i == quoted.size();
}

}  // namespace

std::string index_line(const IndexEntry& e) {
  return fmt::format("[{},{},\"{}\",{},{},{},[{},{},{},{}],{}]", nlohmann::json(e.id).dump(),
                     nlohmann::json(e.campaign).dump(), to_string(e.state), nlohmann::json(e.reason).dump(),
                     nlohmann::json(e.engine).dump(), e.has_checkpoint, e.stamp.summary_mtime_ns, e.stamp.result_size,
                     e.stamp.failure_mtime_ns, e.stamp.params_size, e.label.empty() ? "[]" : e.label);
}

std::optional<IndexLineView> parse_index_view(std::string_view line) {
  Cursor c{line};
  IndexLineView v;
  std::string_view state;
  bool ok = c.expect('[') && c.view(v.id, v.escaped) && c.expect(',') && c.view(v.campaign, v.escaped) &&
            c.expect(',') && c.view(state, v.escaped) && c.expect(',') && c.view(v.reason, v.escaped) &&
            c.expect(',') && c.view(v.engine, v.engine_escaped) && c.expect(',') && c.boolean(v.has_checkpoint) &&
            c.expect(',') && c.expect('[') && c.integer(v.stamp.summary_mtime_ns) && c.expect(',') &&
            c.integer(v.stamp.result_size) && c.expect(',') && c.integer(v.stamp.failure_mtime_ns) &&
            c.expect(',') && c.integer(v.stamp.params_size) && c.expect(']') && c.expect(',') &&
            c.raw_array(v.label) && c.expect(']') && c.i == line.size();
  if (!ok || v.id.empty()) return std::nullopt;
  v.state = state_named(state, ok);
  if (!ok) return std::nullopt;
  return v;
}

std::optional<IndexEntry> parse_index_line(std::string_view line) {
  // The one grammar is parse_index_view's; here the views become strings, unescaped if needed.
  const auto v = parse_index_view(line);
  if (!v) return std::nullopt;
  IndexEntry e;
  const bool ok = text_of(v->id, v->escaped, e.id) && text_of(v->campaign, v->escaped, e.campaign) &&
                  text_of(v->reason, v->escaped, e.reason) && text_of(v->engine, v->engine_escaped, e.engine);
  if (!ok || e.id.empty()) return std::nullopt;
  e.state = v->state;
  e.has_checkpoint = v->has_checkpoint;
  e.stamp = v->stamp;
  e.label.assign(v->label);
  return e;
}

std::string index_header_line(const IndexHeader& h) {
  return nlohmann::json{{"jamflow_index", 2},
                        {"engine", h.engine},
                        {"runs_mtime_ns", h.runs_mtime_ns},
                        {"campaigns_mtime_ns", h.campaigns_mtime_ns}}
      .dump();
}

std::optional<IndexHeader> parse_index_header(std::string_view line) {
  // One line per index: the general parser is fine here.
  const auto j = nlohmann::json::parse(line, nullptr, false);
  if (!j.is_object() || j.value("jamflow_index", 0) != 2) return std::nullopt;
  try {
    return IndexHeader{j.at("engine").get<std::string>(), j.at("runs_mtime_ns").get<std::int64_t>(),
                       j.at("campaigns_mtime_ns").get<std::int64_t>()};
  } catch (const nlohmann::json::exception&) {
    return std::nullopt;
  }
}

void for_each_label_element(std::string_view label, const std::function<void(std::size_t, std::string_view)>& visit) {
  Cursor c{label};
  if (!c.expect('[')) return;
  for (std::size_t k = 0; k < label_keys.size(); ++k) {
    const std::size_t start = c.i;
    if (c.i < label.size() && label[c.i] == '"') {
      std::string_view text;
      bool escaped = false;
      if (!c.view(text, escaped)) return;
    } else {
      c.i = std::min(label.find_first_of(",]", c.i), label.size());
      if (c.i == start || c.i == label.size()) return;  // "[]", or no end
    }
    visit(k, label.substr(start, c.i - start));
    if (!c.expect(',')) return;
  }
}

std::array<std::string, 6> label_cells(const std::string& label) {
  std::array<std::string, 6> cells;
  label_cells(label, cells);
  return cells;
}

void label_cells(std::string_view label, std::array<std::string, 6>& cells) {
  // clear + push_back, not assign("-"): GCC 12 reports a false -Wrestrict on the latter.
  for (auto& c : cells) c.clear(), c.push_back('-');
  for_each_label_element(label, [&](std::size_t k, std::string_view tok) {
    if (tok.front() == '"') {
      cells[k].assign(tok.substr(1, tok.size() - 2));
      return;
    }
    if (tok == "null") return;  // null stays "-"
    double v = 0;
    if (tok.find_first_of(".eE") != std::string_view::npos &&
        std::from_chars(tok.data(), tok.data() + tok.size(), v).ec == std::errc()) {
      cells[k].clear();
      fmt::format_to(std::back_inserter(cells[k]), "{:.6g}", v);
    } else {
      cells[k].assign(tok);
    }
  });
}

}  // namespace jamflow::campaign

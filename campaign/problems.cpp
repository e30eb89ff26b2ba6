#include "campaign/problems.hpp"

#include <algorithm>

#include <fmt/format.h>

namespace jamflow::campaign {

InputError::InputError(std::vector<Problem> p)
    : std::runtime_error(p.empty() ? std::string("bad input")
                                   : format_problem(p.front()) +
                                         (p.size() > 1 ? fmt::format(" (and {} more)", p.size() - 1) : "")),
      problems(std::move(p)) {}

namespace {
std::size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diag = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t up = row[j];
      const bool same = std::tolower(static_cast<unsigned char>(a[i - 1])) ==
                        std::tolower(static_cast<unsigned char>(b[j - 1]));
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diag + (same ? 0 : 1)});
      diag = up;
    }
  }
  return row[b.size()];
}
}  // namespace

std::string did_you_mean(const std::string& word, const std::vector<std::string>& candidates) {
  std::string best;
  std::size_t best_d = std::string::npos;
  for (const auto& c : candidates) {
    const std::size_t d = edit_distance(word, c);
    if (d < best_d) best_d = d, best = c;
  }
  // A suggestion that needs more edits than a third of the word is noise, not help.
  const std::size_t limit = std::max<std::size_t>(2, word.size() / 3);
  return best_d <= limit ? best : std::string();
}

void ProblemList::add(const std::string& pointer, const nlohmann::json& value, const std::string& message) {
  problems_.push_back({file_, pointer.empty() ? std::string("/") : pointer,
                       value.is_discarded() ? std::string() : value.dump(), message});
}

void ProblemList::unknown_key(const std::string& pointer, const std::string& key, const nlohmann::json& value,
                              const std::vector<std::string>& candidates, const std::string& hint) {
  std::string message = fmt::format("unknown key \"{}\"", key);
  const std::string suggestion = did_you_mean(key, candidates);
  if (!suggestion.empty()) message += fmt::format(" (did you mean \"{}\"?)", suggestion);
  if (!hint.empty()) message += "; " + hint;
  add(pointer, value, message);
}

std::string format_problem(const Problem& p) {
  std::string value = p.value;
  if (value.size() > 120) value = value.substr(0, 117) + "...";
  return value.empty() ? fmt::format("{}: {}: {}", p.file, p.pointer, p.message)
                       : fmt::format("{}: {} = {}: {}", p.file, p.pointer, value, p.message);
}

std::string pointer_token(const std::string& key) {
  std::string out;
  for (char c : key) {
    if (c == '~') out += "~0";
    else if (c == '/') out += "~1";
    else out += c;
  }
  return out;
}

}  // namespace jamflow::campaign

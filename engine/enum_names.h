// Names of enum values, one table per enum, read back with a did-you-mean hint: the one
// reader behind every enum a scene file or a command line names ("bound", "p95", ...).
#pragma once

#include <cstddef>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace beams {

template <typename E>
struct NamedValue {
  E value;
  const char* name;
};

// closest of `candidates` to `word` within a small edit distance, or "".
std::string DidYouMean(std::string_view word, const std::vector<std::string>& candidates);

// "\"a\", \"b\" or \"c\"".
std::string QuotedList(const std::vector<std::string>& names);

template <typename E, size_t N>
const char* NameOf(E value, const NamedValue<E> (&table)[N]) {
  for (const NamedValue<E>& v : table)
    if (v.value == value) return v.name;
  return table[0].name;
}

// the value named `word`; nullopt and *expected ("\"a\", \"b\" or \"c\"", with a
// did-you-mean hint when one is close) otherwise.
template <typename E, size_t N>
std::optional<E> ValueOf(std::string_view word, const NamedValue<E> (&table)[N], std::string* expected) {
  std::vector<std::string> names;
  for (const NamedValue<E>& v : table) {
    if (word == v.name) return v.value;
    names.emplace_back(v.name);
  }
  if (expected) {
    const std::string hint = DidYouMean(word, names);
    *expected = QuotedList(names) + (hint.empty() ? "" : " (did you mean \"" + hint + "\"?)");
  }
  return std::nullopt;
}

}  // namespace beams

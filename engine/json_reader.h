// A strict reader over a nlohmann::json object that tracks the JSON path of every field,
// checks types and ranges, and reports unknown keys with a did-you-mean hint. Errors are
// thrown as JsonError and turned into one message by the scene loader (docs/design.md "Errors").
#pragma once

#include <functional>
#include <nlohmann/json.hpp>
#include <set>
#include <string>
#include <string_view>
#include <vector>

#include "engine/enum_names.h"

namespace beams {

struct JsonError {
  std::string path;      // e.g. "beacons[2].power_mw"
  std::string expected;  // e.g. "a number > 0"
  std::string found;     // e.g. "-5"
};

// parses a JSON text (comments allowed) and hands the document to `read`; malformed JSON,
// a JsonError or a type error thrown by `read` becomes one message "SOURCE: PATH: expected
// E, found F" (docs/design.md "Errors"). True when `read` ran to its end.
bool ReadJsonDocument(std::string_view text, const std::string& source,
                      const std::function<void(const nlohmann::json&)>& read, std::string* message);

class JsonReader {
 public:
  // `node` must be an object, else JsonError.
  JsonReader(const nlohmann::json& node, std::string path);

  const std::string& path() const { return path_; }
  bool Has(const char* key) const;

  // optional fields: the default when absent. Ranges are inclusive unless *_exclusive.
  double Number(const char* key, double def, double min, double max);
  double PositiveNumber(const char* key, double def);  // > 0
  double RequiredNumber(const char* key, double min, double max);
  int Integer(const char* key, int def, int min, int max);
  bool Bool(const char* key, bool def);
  std::string String(const char* key, const std::string& def);
  // a string naming one value of `table` (engine/enum_names.h).
  template <typename E, size_t N>
  E Enum(const char* key, const NamedValue<E> (&table)[N], E def) {
    const std::string word = String(key, NameOf(def, table));
    std::string expected;
    if (const std::optional<E> v = ValueOf(word, table, &expected)) return *v;
    throw JsonError{Child(key), expected, "\"" + word + "\""};
  }
  // a raw value (or nullptr when absent); marks the key as known.
  const nlohmann::json* Raw(const char* key);
  // a child object reader (an empty object when absent).
  JsonReader Object(const char* key);
  // each element of an array field (empty when absent).
  std::vector<nlohmann::json> Array(const char* key);

  // throws on the first key never asked for, with a did-you-mean hint.
  void Finish() const;

  std::string Child(const char* key) const;
  static std::string Describe(const nlohmann::json& value);

 private:
  const nlohmann::json& node_;
  std::string path_;
  mutable std::set<std::string> known_;
};

}  // namespace beams

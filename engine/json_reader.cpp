#include "engine/json_reader.h"

#include <algorithm>
#include <cmath>

#include "engine/number_format.h"

namespace beams {

bool ReadJsonDocument(std::string_view text, const std::string& source,
                      const std::function<void(const nlohmann::json&)>& read, std::string* message) {
  nlohmann::json doc;
  try {
    doc = nlohmann::json::parse(text.begin(), text.end(), nullptr, true, /*ignore_comments=*/true);
  } catch (const nlohmann::json::exception& e) {
    *message = source + ": malformed JSON: " + e.what();
    return false;
  }
  try {
    read(doc);
    return true;
  } catch (const JsonError& e) {
    *message = source + ": " + (e.path.empty() ? std::string() : e.path + ": ") + "expected " + e.expected + ", found " + e.found;
  } catch (const nlohmann::json::exception& e) {
    *message = source + ": " + e.what();
  }
  return false;
}

namespace {

const nlohmann::json kEmptyObject = nlohmann::json::object();

}  // namespace

JsonReader::JsonReader(const nlohmann::json& node, std::string path) : node_(node), path_(std::move(path)) {
  if (!node_.is_object()) throw JsonError{path_.empty() ? "(top level)" : path_, "an object", Describe(node_)};
}

std::string JsonReader::Child(const char* key) const { return path_.empty() ? key : path_ + "." + key; }

std::string JsonReader::Describe(const nlohmann::json& v) {
  if (v.is_null()) return "null";
  if (v.is_boolean()) return v.get<bool>() ? "true" : "false";
  if (v.is_number()) return FormatSignificant(v.get<double>());
  if (v.is_string()) return "the string \"" + v.get<std::string>() + "\"";
  if (v.is_array()) return "an array";
  return "an object";
}

bool JsonReader::Has(const char* key) const {
  known_.insert(key);
  return node_.contains(key);
}

const nlohmann::json* JsonReader::Raw(const char* key) {
  known_.insert(key);
  auto it = node_.find(key);
  return it == node_.end() ? nullptr : &*it;
}

double JsonReader::Number(const char* key, double def, double min, double max) {
  const nlohmann::json* v = Raw(key);
  if (!v) return def;
  std::string range = "a number";
  if (std::isfinite(min) && std::isfinite(max)) range += " in [" + FormatSignificant(min) + ", " + FormatSignificant(max) + "]";
  else if (std::isfinite(min)) range += " >= " + FormatSignificant(min);
  else if (std::isfinite(max)) range += " <= " + FormatSignificant(max);
  if (!v->is_number()) throw JsonError{Child(key), range, Describe(*v)};
  const double x = v->get<double>();
  if (!std::isfinite(x)) throw JsonError{Child(key), "a finite number", Describe(*v)};
  if (x < min || x > max) throw JsonError{Child(key), range, Describe(*v)};
  return x;
}

double JsonReader::PositiveNumber(const char* key, double def) {
  const nlohmann::json* v = Raw(key);
  if (!v) return def;
  if (!v->is_number()) throw JsonError{Child(key), "a number > 0", Describe(*v)};
  const double x = v->get<double>();
  if (!std::isfinite(x) || x <= 0) throw JsonError{Child(key), "a finite number > 0", Describe(*v)};
  return x;
}

double JsonReader::RequiredNumber(const char* key, double min, double max) {
  if (!Has(key)) throw JsonError{Child(key), "a number (required field)", "nothing"};
  return Number(key, 0.0, min, max);
}

int JsonReader::Integer(const char* key, int def, int min, int max) {
  const nlohmann::json* v = Raw(key);
  if (!v) return def;
  const std::string range = "an integer in [" + std::to_string(min) + ", " + std::to_string(max) + "]";
  if (!v->is_number_integer() && !(v->is_number_float() && std::floor(v->get<double>()) == v->get<double>()))
    throw JsonError{Child(key), range, Describe(*v)};
  const double x = v->get<double>();
  if (x < min || x > max) throw JsonError{Child(key), range, Describe(*v)};
  return static_cast<int>(x);
}

bool JsonReader::Bool(const char* key, bool def) {
  const nlohmann::json* v = Raw(key);
  if (!v) return def;
  if (!v->is_boolean()) throw JsonError{Child(key), "true or false", Describe(*v)};
  return v->get<bool>();
}

std::string JsonReader::String(const char* key, const std::string& def) {
  const nlohmann::json* v = Raw(key);
  if (!v) return def;
  if (!v->is_string()) throw JsonError{Child(key), "a string", Describe(*v)};
  return v->get<std::string>();
}

JsonReader JsonReader::Object(const char* key) {
  const nlohmann::json* v = Raw(key);
  if (!v) return JsonReader(kEmptyObject, Child(key));
  return JsonReader(*v, Child(key));
}

std::vector<nlohmann::json> JsonReader::Array(const char* key) {
  const nlohmann::json* v = Raw(key);
  if (!v) return {};
  if (!v->is_array()) throw JsonError{Child(key), "an array", Describe(*v)};
  return std::vector<nlohmann::json>(v->begin(), v->end());
}

void JsonReader::Finish() const {
  for (auto it = node_.begin(); it != node_.end(); ++it) {
    if (known_.count(it.key())) continue;
    std::vector<std::string> candidates(known_.begin(), known_.end());
    const std::string hint = DidYouMean(it.key(), candidates);
    std::string expected = "a known field";
    if (!hint.empty()) expected += " (did you mean \"" + hint + "\"?)";
    throw JsonError{Child(it.key().c_str()), expected, "unknown field \"" + it.key() + "\""};
  }
}

}  // namespace beams

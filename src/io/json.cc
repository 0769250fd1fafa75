// Validated JSON access with file lines and JSON pointers in messages.
#include "radarcal/io/json.h"

#include <algorithm>
#include <cmath>

#include "radarcal/io/file_util.h"

namespace radarcal {
namespace {

// Finds where a document fails to parse: parse() reports a number overflow
// (1e400) as out_of_range, without a position, but the SAX interface passes
// the position of every error.
class ErrorLocator : public nlohmann::json_sax<nlohmann::json> {
 public:
  bool null() override { return true; }
  bool boolean(bool) override { return true; }
  bool number_integer(number_integer_t) override { return true; }
  bool number_unsigned(number_unsigned_t) override { return true; }
  bool number_float(number_float_t, const string_t&) override { return true; }
  bool string(string_t&) override { return true; }
  bool binary(binary_t&) override { return true; }
  bool start_object(std::size_t) override { return true; }
  bool key(string_t&) override { return true; }
  bool end_object() override { return true; }
  bool start_array(std::size_t) override { return true; }
  bool end_array() override { return true; }
  bool parse_error(std::size_t position, const std::string&,
                   const nlohmann::json::exception& e) override {
    position_ = position;
    what_ = e.what();
    return false;
  }

  // Characters read up to and including the offending one.
  size_t position() const { return position_; }
  // The reason without nlohmann's "[json.exception...] parse error at ...:".
  std::string reason() const {
    std::string what = what_;
    if (what.rfind("[", 0) == 0 && what.find("] ") != std::string::npos)
      what.erase(0, what.find("] ") + 2);
    if (what.rfind("parse error", 0) == 0 &&
        what.find(": ") != std::string::npos)
      what.erase(0, what.find(": ") + 2);
    return what;
  }

 private:
  size_t position_ = 0;
  std::string what_;
};

// The line of the offending character; at the end of the input, the line of
// the last non-blank character (where a truncated document stops).
int ErrorLine(const std::string& content, size_t position) {
  size_t last = position > 0 ? position - 1 : 0;
  if (position > content.size()) last = content.find_last_not_of(" \t\r\n");
  last = std::min(last, content.size());
  return 1 + static_cast<int>(
                 std::count(content.begin(), content.begin() + last, '\n'));
}

}  // namespace

bool ReadJsonFile(const std::string& path, nlohmann::json* json,
                  std::string* error) {
  std::string content;
  if (!ReadFileToString(path, &content, error)) return false;
  if (content.compare(0, 3, "\xEF\xBB\xBF") == 0) content.erase(0, 3);
  if (content.find_first_not_of(" \t\r\n") == std::string::npos) {
    *error = InputError(path, 0, "empty file");
    return false;
  }
  try {
    *json = nlohmann::json::parse(content);
  } catch (const nlohmann::json::exception&) {
    ErrorLocator locator;
    nlohmann::json::sax_parse(content, &locator);
    *error = InputError(path, ErrorLine(content, locator.position()),
                        "invalid JSON: " + locator.reason());
    return false;
  }
  if (!json->is_object()) {
    *error = JsonError(path, "", "the document must be a JSON object");
    return false;
  }
  return true;
}

nlohmann::ordered_json JsonNumberOrNull(double value) {
  return std::isfinite(value) ? nlohmann::ordered_json(value)
                              : nlohmann::ordered_json(nullptr);
}

std::string JsonError(const std::string& path, const std::string& pointer,
                      const std::string& reason) {
  return path + ":" + (pointer.empty() ? "/" : pointer) + ": " + reason;
}

JsonFields::JsonFields(std::string path, std::string pointer,
                       const nlohmann::json& object)
    : path_(std::move(path)), pointer_(std::move(pointer)), object_(object) {
  if (!object_.is_object()) Fail(nullptr, "must be a JSON object");
}

const nlohmann::json* JsonFields::Get(const char* key) const {
  if (!object_.is_object()) return nullptr;
  const auto it = object_.find(key);
  if (it == object_.end() || it->is_null()) return nullptr;
  return &*it;
}

bool JsonFields::Has(const char* key) const { return Get(key) != nullptr; }

void JsonFields::Fail(const char* key, const std::string& reason) {
  if (!ok()) return;
  error_ = JsonError(path_, key == nullptr ? pointer_ : pointer_ + "/" + key,
                     reason);
}

void JsonFields::Absorb(const JsonFields& nested) {
  if (ok() && !nested.ok()) error_ = nested.error();
}

void JsonFields::Number(const char* key, double* value) {
  if (!ok()) return;
  if (!Has(key)) return Fail(key, "required number is missing");
  OptionalNumber(key, value);
}

void JsonFields::OptionalNumber(const char* key, double* value) {
  if (!ok()) return;
  const nlohmann::json* j = Get(key);
  if (j == nullptr) return;
  if (!j->is_number()) return Fail(key, "must be a number, got " + j->dump());
  const double v = j->get<double>();
  if (!std::isfinite(v)) return Fail(key, "must be finite");
  *value = v;
}

void JsonFields::String(const char* key, std::string* value) {
  if (!ok()) return;
  if (!Has(key)) return Fail(key, "required string is missing");
  OptionalString(key, value);
  if (ok() && value->empty()) Fail(key, "must not be empty");
}

void JsonFields::OptionalString(const char* key, std::string* value) {
  if (!ok()) return;
  const nlohmann::json* j = Get(key);
  if (j == nullptr) return;
  if (!j->is_string()) return Fail(key, "must be a string, got " + j->dump());
  *value = j->get<std::string>();
}

void JsonFields::OptionalBool(const char* key, bool* value) {
  if (!ok()) return;
  const nlohmann::json* j = Get(key);
  if (j == nullptr) return;
  if (!j->is_boolean())
    return Fail(key, "must be true or false, got " + j->dump());
  *value = j->get<bool>();
}

void JsonFields::OptionalInteger(const char* key, long long* value) {
  if (!ok()) return;
  const nlohmann::json* j = Get(key);
  if (j == nullptr) return;
  if (!j->is_number_integer())
    return Fail(key, "must be an integer, got " + j->dump());
  *value = j->get<long long>();
}

void JsonFields::OptionalNumberList(const char* key,
                                    std::vector<double>* values) {
  if (!ok()) return;
  const nlohmann::json* j = Get(key);
  if (j == nullptr) return;
  std::vector<double> parsed;
  if (j->is_number()) {
    parsed.push_back(j->get<double>());
  } else if (j->is_array() && !j->empty()) {
    for (const nlohmann::json& item : *j) {
      if (!item.is_number()) return Fail(key, "must hold only numbers");
      parsed.push_back(item.get<double>());
    }
  } else {
    return Fail(key, "must be a number or a non-empty list of numbers");
  }
  for (double v : parsed) {
    if (!std::isfinite(v)) return Fail(key, "must be finite");
  }
  *values = std::move(parsed);
}

const nlohmann::json* JsonFields::Object(const char* key, bool required) {
  if (!ok()) return nullptr;
  const nlohmann::json* j = Get(key);
  if (j == nullptr) {
    if (required) Fail(key, "required object is missing");
    return nullptr;
  }
  if (!j->is_object()) {
    Fail(key, "must be a JSON object");
    return nullptr;
  }
  return j;
}

const nlohmann::json* JsonFields::Array(const char* key, bool required) {
  if (!ok()) return nullptr;
  const nlohmann::json* j = Get(key);
  if (j == nullptr) {
    if (required) Fail(key, "required list is missing");
    return nullptr;
  }
  if (!j->is_array()) {
    Fail(key, "must be a JSON list");
    return nullptr;
  }
  return j;
}

void JsonFields::OnlyKeys(std::initializer_list<const char*> known) {
  if (!ok() || !object_.is_object()) return;
  for (const auto& item : object_.items()) {
    const bool is_known =
        std::any_of(known.begin(), known.end(),
                    [&](const char* k) { return item.key() == k; });
    if (!is_known) {
      std::string list;
      for (const char* k : known)
        list += std::string(list.empty() ? "" : ", ") + k;
      return Fail(item.key().c_str(), "unknown key (known keys: " + list + ")");
    }
  }
}

}  // namespace radarcal

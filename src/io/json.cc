// Validated JSON access with file lines and JSON pointers in messages.
#include "radarcal/io/json.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <set>
#include <sstream>
#include <utility>

#include "radarcal/core/limits.h"
#include "radarcal/core/number_text.h"
#include "radarcal/io/file_util.h"

namespace radarcal {
namespace {

constexpr double kNaNValue = std::numeric_limits<double>::quiet_NaN();

// One pass over the document before any value is built: finds where it fails
// to parse (parse() reports a number overflow such as 1e400 as out_of_range,
// without a position, but the SAX interface passes the position of every
// error), refuses nesting deeper than limits::kMaxJsonDepth and duplicate keys,
// and knows the JSON pointer of the value where it stopped.
class Validator : public nlohmann::json_sax<nlohmann::json> {
 public:
  bool null() override { return Value(); }
  bool boolean(bool) override { return Value(); }
  bool number_integer(number_integer_t) override { return Value(); }
  bool number_unsigned(number_unsigned_t) override { return Value(); }
  bool number_float(number_float_t, const string_t&) override {
    return Value();
  }
  bool string(string_t&) override { return Value(); }
  bool binary(binary_t&) override { return Value(); }
  bool start_object(std::size_t) override { return Open(false); }
  bool key(string_t& key) override {
    Frame& frame = frames_.back();
    frame.key = key;
    if (!frame.keys.insert(key).second) {
      reason_ = "duplicate key \"" + Printable(key) + "\"";
      pointer_ = frame.pointer + "/" + JsonPointerToken(key);
      return false;
    }
    return true;
  }
  bool end_object() override { return Close(); }
  bool start_array(std::size_t) override { return Open(true); }
  bool end_array() override { return Close(); }
  bool parse_error(std::size_t position, const std::string&,
                   const nlohmann::json::exception& e) override {
    syntax_error_ = true;
    position_ = position;
    std::string what = e.what();
    if (what.rfind("[", 0) == 0 && what.find("] ") != std::string::npos)
      what.erase(0, what.find("] ") + 2);
    if (what.rfind("parse error", 0) == 0 &&
        what.find(": ") != std::string::npos)
      what.erase(0, what.find(": ") + 2);
    reason_ = "invalid JSON: " + Printable(what, 200);
    return false;
  }

  // A syntax error has a position (characters read up to and including the
  // offending one); a semantic one (depth, duplicate key) a JSON pointer.
  bool syntax_error() const { return syntax_error_; }
  size_t position() const { return position_; }
  const std::string& pointer() const { return pointer_; }
  const std::string& reason() const { return reason_; }

 private:
  struct Frame {
    bool array = false;
    long count = 0;       // values seen in an array
    std::string key;      // the last key of an object
    std::string pointer;  // of this container
    std::set<std::string> keys;
  };

  // The pointer of the value that starts now, counting it in its array.
  std::string ValuePointer() {
    if (frames_.empty()) return "";
    Frame& parent = frames_.back();
    return parent.pointer + "/" +
           (parent.array ? std::to_string(parent.count++)
                         : JsonPointerToken(parent.key));
  }
  bool Value() {
    ValuePointer();
    return true;
  }
  bool Open(bool array) {
    std::string pointer = ValuePointer();
    if (static_cast<int>(frames_.size()) >= limits::kMaxJsonDepth) {
      pointer_ = pointer;
      reason_ = "nesting deeper than " + std::to_string(limits::kMaxJsonDepth) +
                " levels";
      return false;
    }
    frames_.push_back(Frame());
    frames_.back().array = array;
    frames_.back().pointer = std::move(pointer);
    return true;
  }
  bool Close() {
    frames_.pop_back();
    return true;
  }

  std::vector<Frame> frames_;
  bool syntax_error_ = false;
  size_t position_ = 0;
  std::string pointer_;
  std::string reason_;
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
  if (!ReadFileToString(path, &content, error, limits::kMaxJsonBytes))
    return false;
  return ParseJsonText(std::move(content), path, json, error);
}

bool ParseJsonText(std::string content, const std::string& path,
                   nlohmann::json* json, std::string* error) {
  if (content.size() > limits::kMaxJsonBytes) {
    *error = TooLargeError(path, limits::kMaxJsonBytes);
    return false;
  }
  if (content.compare(0, 3, "\xEF\xBB\xBF") == 0) content.erase(0, 3);
  if (content.find_first_not_of(" \t\r\n") == std::string::npos) {
    *error = InputError(path, 0, "empty file");
    return false;
  }
  Validator validator;
  if (!nlohmann::json::sax_parse(content, &validator)) {
    *error = validator.syntax_error()
                 ? InputError(path, ErrorLine(content, validator.position()),
                              validator.reason())
                 : JsonError(path, validator.pointer(), validator.reason());
    return false;
  }
  *json = nlohmann::json::parse(content, nullptr, false);
  if (json->is_discarded()) {  // the validator accepted what parse refuses
    *error = InputError(path, 0, "invalid JSON");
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

std::string JsonPointerToken(const std::string& key) {
  std::string token;
  for (char c : key) {
    if (c == '~') {
      token += "~0";
    } else if (c == '/') {
      token += "~1";
    } else {
      token += c;
    }
  }
  return Printable(token);
}

std::string JsonValueSummary(const nlohmann::json& value) {
  switch (value.type()) {
    case nlohmann::json::value_t::null:
      return "null";
    case nlohmann::json::value_t::boolean:
      return value.get<bool>() ? "true" : "false";
    case nlohmann::json::value_t::string:
      return "the string \"" + Printable(value.get<std::string>(), 32) + "\"";
    case nlohmann::json::value_t::array:
      return "a list of " + std::to_string(value.size()) + " items";
    case nlohmann::json::value_t::object:
      return "an object";
    case nlohmann::json::value_t::number_integer:
    case nlohmann::json::value_t::number_unsigned:
    case nlohmann::json::value_t::number_float:
      return value.dump();
    default:
      return "a value of another type";
  }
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
  error_ = JsonError(
      path_, key == nullptr ? pointer_ : pointer_ + "/" + JsonPointerToken(key),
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
  if (!j->is_number())
    return Fail(key, "must be a number, got " + JsonValueSummary(*j));
  const double v = j->get<double>();
  if (!std::isfinite(v)) return Fail(key, "must be finite");
  *value = v;
}

void JsonFields::NumberIn(const char* key, double low, double high,
                          double* value) {
  if (!ok()) return;
  if (!Has(key)) return Fail(key, "required number is missing");
  OptionalNumberIn(key, low, high, value);
}

void JsonFields::OptionalNumberIn(const char* key, double low, double high,
                                  double* value) {
  double v = kNaNValue;
  OptionalNumber(key, &v);
  if (!ok() || std::isnan(v)) return;
  if (v < low || v > high) {
    ClassicOStringStream reason;
    reason << "must lie in [" << low << ", " << high << "], got " << v;
    return Fail(key, reason.str());
  }
  *value = v;
}

void JsonFields::String(const char* key, std::string* value) {
  if (!ok()) return;
  if (!Has(key)) return Fail(key, "required string is missing");
  OptionalString(key, value);
  if (ok() && value->empty()) Fail(key, "must not be empty");
}

void JsonFields::Id(const char* key, std::string* value) {
  String(key, value);
  if (!ok()) return;
  const std::string& id = *value;
  const bool has_control = std::any_of(id.begin(), id.end(), [](char c) {
    return static_cast<unsigned char>(c) < 0x20 || c == 0x7f;
  });
  if (id.size() > 64) return Fail(key, "an id has at most 64 characters");
  if (has_control || id.find(',') != std::string::npos) {
    return Fail(key, "id \"" + Printable(id) +
                         "\" must not hold commas or control characters");
  }
  if (id.front() == ' ' || id.back() == ' ' || id.front() == '#') {
    return Fail(key, "id \"" + Printable(id) +
                         "\" must not start with '#' or a blank, nor end "
                         "with a blank");
  }
}

void JsonFields::OptionalString(const char* key, std::string* value) {
  if (!ok()) return;
  const nlohmann::json* j = Get(key);
  if (j == nullptr) return;
  if (!j->is_string())
    return Fail(key, "must be a string, got " + JsonValueSummary(*j));
  *value = j->get<std::string>();
}

void JsonFields::OptionalBool(const char* key, bool* value) {
  if (!ok()) return;
  const nlohmann::json* j = Get(key);
  if (j == nullptr) return;
  if (!j->is_boolean())
    return Fail(key, "must be true or false, got " + JsonValueSummary(*j));
  *value = j->get<bool>();
}

void JsonFields::OptionalInteger(const char* key, long long* value) {
  if (!ok()) return;
  const nlohmann::json* j = Get(key);
  if (j == nullptr) return;
  if (!j->is_number_integer())
    return Fail(key, "must be an integer, got " + JsonValueSummary(*j));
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

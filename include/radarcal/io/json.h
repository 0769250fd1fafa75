// JSON reading with validation: syntax errors give "path:line: reason",
// semantic errors "path:/json/pointer: reason". Used by every JSON reader
// (network, calibration, truth, problem files).
#ifndef RADARCAL_IO_JSON_H_
#define RADARCAL_IO_JSON_H_

#include <initializer_list>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace radarcal {

// Reads and parses a JSON file (a UTF-8 BOM is accepted). Refuses files over
// limits::kMaxJsonBytes, nesting deeper than limits::kMaxJsonDepth and
// duplicate keys, each with the JSON pointer where it happens.
bool ReadJsonFile(const std::string& path, nlohmann::json* json,
                  std::string* error);

// ReadJsonFile's checks on a document already in memory; `path` names it in
// messages.
bool ParseJsonText(std::string content, const std::string& path,
                   nlohmann::json* json, std::string* error);

// A finite number as JSON, anything else (NaN: "not estimated", "not valid") as
// null.
nlohmann::ordered_json JsonNumberOrNull(double value);

// A key as one JSON pointer token (RFC 6901: "~" -> "~0", "/" -> "~1"), with
// control characters escaped and long keys cut, so a message stays one line.
std::string JsonPointerToken(const std::string& key);

// A value as a message shows it: its type, or a number, or the start of a
// string; never the whole of a list or an object.
std::string JsonValueSummary(const nlohmann::json& value);

// "path:pointer: reason"; an empty pointer names the document root "/".
std::string JsonError(const std::string& path, const std::string& pointer,
                      const std::string& reason);

// Typed, validated access to the members of one JSON object. The first failure
// is kept; later calls do nothing, so a reader checks ok() once at the end:
//   JsonFields f(path, "/radars/0", object);
//   f.Number("east_m", &east);
//   if (!f.ok()) return Fail(f.error());
class JsonFields {
 public:
  JsonFields(std::string path, std::string pointer,
             const nlohmann::json& object);

  bool ok() const { return error_.empty(); }
  const std::string& error() const { return error_; }
  const std::string& pointer() const { return pointer_; }

  // True when the key is present (and not null).
  bool Has(const char* key) const;

  // Required finite number.
  void Number(const char* key, double* value);
  // Optional finite number; `value` is left unchanged when the key is absent.
  void OptionalNumber(const char* key, double* value);
  // The same, and the number must lie in [low, high] (the plausible range of
  // the field, core/limits.h).
  void NumberIn(const char* key, double low, double high, double* value);
  void OptionalNumberIn(const char* key, double low, double high,
                        double* value);
  // Required non-empty string.
  void String(const char* key, std::string* value);
  void OptionalString(const char* key, std::string* value);
  // Required radar id: 1 to 64 characters, no control characters, no comma
  // (ids are CSV fields), no leading or trailing blank. Safe to print.
  void Id(const char* key, std::string* value);
  void OptionalBool(const char* key, bool* value);
  void OptionalInteger(const char* key, long long* value);
  // Optional list of finite numbers (a single number is accepted as a
  // one-element list).
  void OptionalNumberList(const char* key, std::vector<double>* values);
  // Sub-object or array; nullptr (and an error if required) when absent or
  // mistyped.
  const nlohmann::json* Object(const char* key, bool required);
  const nlohmann::json* Array(const char* key, bool required);

  // Fails on any key not in `known` (catches typos such as "azimuth_sigma").
  void OnlyKeys(std::initializer_list<const char*> known);

  // Records a failure at `key` (or the object itself when key is null).
  void Fail(const char* key, const std::string& reason);

  // Takes over the first failure of a nested object's reader.
  void Absorb(const JsonFields& nested);

 private:
  const nlohmann::json* Get(const char* key) const;

  std::string path_;
  std::string pointer_;
  const nlohmann::json& object_;
  std::string error_;
};

}  // namespace radarcal

#endif  // RADARCAL_IO_JSON_H_

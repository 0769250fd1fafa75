// Every user-facing setting of the estimators, once: its name (the command-line
// flag, the Python keyword, the key in study.json), a one-line help with its
// unit, its type, and how to read and write it on the options struct. The
// default of a setting is whatever the struct's default is, so a flag, the
// Python module and study.json can never disagree with the library. (COLMAP's
// option manager binds its flags to struct fields the same way.)
//
// To add a setting: add the field with its default and comment to its struct,
// check it in the struct's Check(), and add one line to the table in
// option_table.cc. Flags, help, the Python module and study.json follow.
#ifndef RADARCAL_ESTIMATORS_OPTION_TABLE_H_
#define RADARCAL_ESTIMATORS_OPTION_TABLE_H_

#include <functional>
#include <string>
#include <vector>

#include "radarcal/estimators/batch.h"
#include "radarcal/estimators/epoch_average.h"

namespace radarcal {

enum class OptionType {
  kDouble,
  kInt,
  kBool,
  kString,
  kOptionalDouble,  // a number, or "" for "not set"
};

// "double", "int32", "bool", "string", "double or empty".
const char* OptionTypeName(OptionType type);

template <typename Options>
struct OptionField {
  std::string name;
  std::string help;
  OptionType type;
  // The value as canonical text: shortest round-trip decimal, "true"/"false",
  // "" for an unset optional.
  std::function<std::string(const Options&)> get;
  // Parses `text` into the field; false (with why) when it is malformed. The
  // meaning of a well-formed value is checked by Options::Check().
  std::function<bool(const std::string& text, Options* options,
                     std::string* why)>
      set;
};

template <typename Options>
using OptionTable = std::vector<OptionField<Options>>;

// The batch estimator's settings (model and solve).
const OptionTable<BatchOptions>& BatchOptionTable();

// The paper baseline's settings. The radar that starts Gauss-Newton is chosen
// by id on the command line (it needs the network), so it is not in here.
const OptionTable<EpochAverageOptions>& EpochAverageOptionTable();

// The field called `name`, or null.
template <typename Options>
const OptionField<Options>* FindOption(const OptionTable<Options>& table,
                                       const std::string& name) {
  for (const OptionField<Options>& field : table) {
    if (field.name == name) return &field;
  }
  return nullptr;
}

// Shortest text that reads back as exactly `value` (locale-independent).
std::string OptionNumberText(double value);

}  // namespace radarcal

#endif  // RADARCAL_ESTIMATORS_OPTION_TABLE_H_

// The key table with its bindings. Internal to imupos::config: the loader and the writer use
// it; tools see the public KeySpec through Spec().
#pragma once

#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "imupos/config/config.hpp"

namespace imupos::config::detail {

// A key of the table: its public description and its binding to one member of Config.
struct Entry {
  KeySpec spec;
  // The range without the cross-key rules, for messages with the unit ("> 0" of "> 0 s").
  std::string own_range;
  // What a value of this type must be: "must be a number", "must be an integer", ...
  std::string type_rule;
  // Stores the scalar `text` (quoted: written in quotes in the YAML) in the bound member of
  // `config`; returns the rule broken ("must be > 0 s") and leaves config alone when the value
  // is not valid.
  std::function<std::optional<std::string>(const std::string& text, bool quoted, Config& config)>
      parse;
  // The bound member of `config` written as in YAML.
  std::function<std::string(const Config& config)> format;
  // Whether the bound members of `a` and `b` are equal (doubles compared exactly).
  std::function<bool(const Config& a, const Config& b)> equal;
};

// A rule between two keys, checked once every key has been read.
struct CrossRule {
  std::string key;        // the key whose value is reported
  std::string relation;   // ">="
  std::string other_key;  // the key it is compared with
  std::function<bool(const Config& config)> holds;
};

// A key under a name it had before: still read, reported as renamed. Not in Spec().
struct RenamedKey {
  std::string old_key;
  std::string key;  // in the table
};

// Every key once, in the order of the file, grouped by section.
const std::vector<Entry>& Entries();
const std::vector<CrossRule>& CrossRules();
const std::vector<RenamedKey>& RenamedKeys();
// nullptr for a key not in the table.
const Entry* FindEntry(const std::string& key);
// nullptr for a name that is no old name of a key.
const RenamedKey* FindRenamed(const std::string& old_key);

}  // namespace imupos::config::detail

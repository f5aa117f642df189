#pragma once
// Validating access to a JSON object: every read names its field path, every
// type or range error names the file, the field and what was expected, and
// finish() rejects keys nobody read (a misspelt key never means "default").

#include <set>
#include <stdexcept>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "sim/types.h"

namespace vslsph {

/// A user error in an input file: file, field path and what was expected.
class InputError : public std::runtime_error {
 public:
  InputError(const std::string& file, const std::string& field, const std::string& what)
      : std::runtime_error(file + ": " + (field.empty() ? "" : field + ": ") + what), file_(file), field_(field) {}
  const std::string& file() const { return file_; }
  const std::string& field() const { return field_; }

 private:
  std::string file_, field_;
};

class JsonObject {
 public:
  /// `value` must outlive this reader. Throws InputError if it is not an object.
  JsonObject(const nlohmann::json& value, std::string path, std::string file);

  const std::string& path() const { return path_; }
  const std::string& file() const { return file_; }
  bool has(const std::string& key) const { return value_.contains(key); }

  Real number(const std::string& key, Real fallback);
  Real required_number(const std::string& key);
  /// A number > 0 (or >= 0 with allow_zero).
  Real positive(const std::string& key, Real fallback, bool allow_zero = false);
  Real required_positive(const std::string& key);
  long integer(const std::string& key, long fallback, long min, long max);
  bool boolean(const std::string& key, bool fallback);
  std::string string(const std::string& key, const std::string& fallback);
  /// A string that must be one of `choices`.
  std::string choice(const std::string& key, const std::string& fallback, const std::vector<std::string>& choices);
  /// An array of exactly n finite numbers.
  std::vector<Real> numbers(const std::string& key, std::size_t n, const std::vector<Real>& fallback);
  std::vector<Real> required_numbers(const std::string& key, std::size_t n);

  JsonObject object(const std::string& key);
  /// An array of objects; `required_nonempty` rejects a missing or empty one.
  std::vector<JsonObject> objects(const std::string& key, bool required_nonempty);
  /// The raw value of a key (marked as read), or null.
  const nlohmann::json& raw(const std::string& key);

  /// Throws InputError naming the first key that was never read.
  void finish() const;

  /// Throws InputError for `key` with the message `what`.
  [[noreturn]] void fail(const std::string& key, const std::string& what) const;
  std::string field(const std::string& key) const { return path_.empty() ? key : path_ + "." + key; }

 private:
  const nlohmann::json* get(const std::string& key);

  const nlohmann::json& value_;
  std::string path_, file_;
  std::set<std::string> read_;
};

/// Human name of a JSON value's type for error messages ("a string", "an array").
std::string json_type_name(const nlohmann::json& value);

}  // namespace vslsph

// Typed fields out of one TOML document (toml++), naming "table.key" and the
// value's own text in every error: the reader behind scene.cpp and the
// solve's [problem]/[solve] tables (solve/solve_spec.cpp).
//
// Numbers are exact: a string "1/3", an integer, or a TOML float read from its
// literal text, so 0.1 is 1/10 (parse_rational in scalar.hpp).
#pragma once

#include "arith/scalar.hpp"

#include <toml++/toml.h>

#include <map>
#include <optional>
#include <set>
#include <string>
#include <vector>

namespace enrich {

class TomlReader {
 public:
  TomlReader(const toml::table& root, const std::string& text, std::string origin);

  /// Throws BadInput("origin: field", value, why).
  [[noreturn]] void fail(const std::string& field, const std::string& value, const std::string& why) const;

  /// Unknown tables or keys are errors: a typo must not be silently ignored.
  /// `schema` maps each table to its keys (an empty set: a plain top-level
  /// value such as `description`); `foreign` tables are left to their reader.
  void allow(const std::map<std::string, std::set<std::string>>& schema,
             const std::set<std::string>& foreign = {}) const;
  /// The same for one table, if present.
  void allow_table(const std::string& table, const std::set<std::string>& keys) const;

  bool has_table(const std::string& table) const { return root_.contains(table); }
  const toml::node* find(const std::string& table, const std::string& key) const;
  bool has(const std::string& table, const std::string& key) const { return find(table, key) != nullptr; }
  const toml::node& require(const std::string& table, const std::string& key) const;

  /// The source text of a node, for error messages and exact floats.
  std::string literal(const toml::node& n) const;

  Rational number(const toml::node& n, const std::string& field) const;
  std::vector<Rational> numbers(const toml::node& n, const std::string& field, long max_count) const;
  long integer(const toml::node& n, const std::string& field, long lo, long hi) const;
  std::string string(const toml::node& n, const std::string& field) const;
  std::vector<std::string> strings(const toml::node& n, const std::string& field) const;
  bool boolean(const toml::node& n, const std::string& field) const;

  /// table.key if present (then validated as above).
  std::optional<Rational> number(const std::string& table, const std::string& key) const;
  std::optional<long> integer(const std::string& table, const std::string& key, long lo, long hi) const;
  std::optional<std::string> string(const std::string& table, const std::string& key) const;
  std::optional<bool> boolean(const std::string& table, const std::string& key) const;

  const std::string& origin() const { return origin_; }

 private:
  const toml::table& root_;
  std::vector<std::string> lines_;
  std::string origin_;
};

}  // namespace enrich

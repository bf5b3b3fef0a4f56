#include "scene/toml_reader.hpp"

#include "arith/errors.hpp"

#include <algorithm>
#include <sstream>

namespace enrich {

TomlReader::TomlReader(const toml::table& root, const std::string& text, std::string origin)
    : root_(root), origin_(std::move(origin)) {
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) lines_.push_back(line);
}

void TomlReader::fail(const std::string& field, const std::string& value, const std::string& why) const {
  throw BadInput(origin_ + ": " + field, value, why);
}

void TomlReader::allow(const std::map<std::string, std::set<std::string>>& schema,
                       const std::set<std::string>& foreign) const {
  for (const auto& [table_key, node] : root_) {
    const std::string table(table_key.str());
    if (foreign.count(table)) continue;  // validated by the reader that owns it
    auto it = schema.find(table);
    if (it == schema.end()) fail(table, "[" + table + "]", "unknown table");
    if (it->second.empty()) continue;  // a plain top-level value, e.g. description
    const auto* t = node.as_table();
    if (!t) fail(table, literal(node), "must be a table [" + table + "]");
    for (const auto& [key, value] : *t)
      if (!it->second.count(std::string(key.str())))
        fail(table + "." + std::string(key.str()), literal(value), "unknown field");
  }
}

void TomlReader::allow_table(const std::string& table, const std::set<std::string>& keys) const {
  const auto* node = root_.get(table);
  if (!node) return;
  const auto* t = node->as_table();
  if (!t) fail(table, literal(*node), "must be a table [" + table + "]");
  for (const auto& [key, value] : *t)
    if (!keys.count(std::string(key.str()))) fail(table + "." + std::string(key.str()), literal(value), "unknown field");
}

const toml::node* TomlReader::find(const std::string& table, const std::string& key) const {
  const auto* t = root_[table].as_table();
  return t ? t->get(key) : nullptr;
}

const toml::node& TomlReader::require(const std::string& table, const std::string& key) const {
  const auto* n = find(table, key);
  if (!n) fail(table + "." + key, "(missing)", "required field");
  return *n;
}

std::string TomlReader::literal(const toml::node& n) const {
  const auto& src = n.source();
  if (n.is_string()) return "\"" + std::string(*n.value<std::string_view>()) + "\"";
  if (src.begin.line == src.end.line && src.begin.line >= 1 && src.begin.line <= lines_.size()) {
    const std::string& line = lines_[src.begin.line - 1];
    const std::size_t from = src.begin.column - 1, to = src.end.column - 1;
    if (from < to && to <= line.size()) return line.substr(from, to - from);
  }
  std::ostringstream os;
  os << "(" << n.type() << ")";
  return os.str();
}

Rational TomlReader::number(const toml::node& n, const std::string& field) const {
  std::string text;
  if (n.is_string()) {
    text = std::string(*n.value<std::string_view>());
  } else if (n.is_integer() || n.is_floating_point()) {
    text = literal(n);
    text.erase(std::remove(text.begin(), text.end(), '_'), text.end());  // TOML 1_000
  } else {
    fail(field, literal(n), "must be a number or a string such as \"1/3\"");
  }
  auto q = parse_rational(text);
  if (!q)
    fail(field, literal(n),
         "not an exact number (write n, n/d or a decimal d.ddd[e±x], |exponent| ≤ " +
             std::to_string(max_decimal_exponent) + ")");
  return *q;
}

std::vector<Rational> TomlReader::numbers(const toml::node& n, const std::string& field, long max_count) const {
  const auto* arr = n.as_array();
  if (!arr) fail(field, literal(n), "must be an array of numbers");
  if (static_cast<long>(arr->size()) > max_count)
    fail(field, "[" + std::to_string(arr->size()) + " entries]", "more than the limit of " + std::to_string(max_count));
  std::vector<Rational> out;
  out.reserve(arr->size());
  for (std::size_t i = 0; i < arr->size(); ++i) out.push_back(number((*arr)[i], field + "[" + std::to_string(i) + "]"));
  return out;
}

long TomlReader::integer(const toml::node& n, const std::string& field, long lo, long hi) const {
  // is_integer() first: toml++'s value<int64_t>() on a float such as 1e300
  // casts it to int64_t, which is undefined (found by fuzz_eval).
  if (!n.is_integer()) fail(field, literal(n), "must be an integer");
  const auto v = n.value<int64_t>();
  if (!v) fail(field, literal(n), "must be an integer");
  if (*v < lo || *v > hi) fail(field, literal(n), "must be between " + std::to_string(lo) + " and " + std::to_string(hi));
  return static_cast<long>(*v);
}

std::string TomlReader::string(const toml::node& n, const std::string& field) const {
  if (!n.is_string()) fail(field, literal(n), "must be a string");
  return std::string(*n.value<std::string_view>());
}

std::vector<std::string> TomlReader::strings(const toml::node& n, const std::string& field) const {
  const auto* arr = n.as_array();
  if (!arr) fail(field, literal(n), "must be an array of strings");
  std::vector<std::string> out;
  for (std::size_t i = 0; i < arr->size(); ++i) out.push_back(string((*arr)[i], field + "[" + std::to_string(i) + "]"));
  return out;
}

bool TomlReader::boolean(const toml::node& n, const std::string& field) const {
  if (!n.is_boolean()) fail(field, literal(n), "must be true or false");
  return *n.value<bool>();
}

std::optional<Rational> TomlReader::number(const std::string& table, const std::string& key) const {
  const auto* n = find(table, key);
  return n ? std::optional<Rational>(number(*n, table + "." + key)) : std::nullopt;
}

std::optional<long> TomlReader::integer(const std::string& table, const std::string& key, long lo, long hi) const {
  const auto* n = find(table, key);
  return n ? std::optional<long>(integer(*n, table + "." + key, lo, hi)) : std::nullopt;
}

std::optional<std::string> TomlReader::string(const std::string& table, const std::string& key) const {
  const auto* n = find(table, key);
  return n ? std::optional<std::string>(string(*n, table + "." + key)) : std::nullopt;
}

std::optional<bool> TomlReader::boolean(const std::string& table, const std::string& key) const {
  const auto* n = find(table, key);
  return n ? std::optional<bool>(boolean(*n, table + "." + key)) : std::nullopt;
}

}  // namespace enrich

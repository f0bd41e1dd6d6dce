#include "engine/config_reader.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "engine/input_file.h"
#include "engine/nearest_name.h"

namespace fesarm {
namespace {

std::vector<std::string> split_key(const std::string& key) {
  std::vector<std::string> parts;
  std::string cur;
  for (char c : key) {
    if (c == '.') {
      parts.push_back(cur);
      cur.clear();
    } else {
      cur += c;
    }
  }
  parts.push_back(cur);
  return parts;
}

void collect_leaves(const toml::table& t, const std::string& prefix,
                    std::vector<std::pair<std::string, const toml::node*>>& out) {
  for (const auto& [k, v] : t) {
    const std::string key = prefix.empty() ? std::string(k.str()) : prefix + "." + std::string(k.str());
    if (const toml::table* sub = v.as_table())
      collect_leaves(*sub, key, out);
    else
      out.emplace_back(key, &v);
  }
}

std::string node_text(const toml::node& n) {
  std::ostringstream s;
  if (const auto* str = n.as_string())
    s << '"' << str->get() << '"';
  else if (const auto* arr = n.as_array())
    s << *arr;
  else if (const auto* tab = n.as_table())
    s << "{table}" << (tab->empty() ? "" : "");
  else
    n.visit([&](const auto& v) { s << v; });
  return s.str();
}

}  // namespace

Config Config::from_file(const std::string& path, const std::vector<std::string>& overrides) {
  Config c;
  c.source_ = path;
  std::string text;
  try {
    text = read_regular_file(path);
  } catch (const InputFileError& e) {
    throw ConfigError("config '" + path + "': cannot read file: " + e.what());
  }
  try {
    c.root_ = toml::parse(text, path);
  } catch (const toml::parse_error& e) {
    std::ostringstream msg;
    const auto& src = e.source();
    if (src.begin.line == 0)  // toml++ reports unreadable files with no position
      msg << "config '" << path << "': cannot read file: " << e.description();
    else
      msg << "config '" << path << "' line " << src.begin.line << ", column " << src.begin.column
          << ": malformed TOML: " << e.description();
    throw ConfigError(msg.str());
  }
  for (const std::string& o : overrides) c.apply_override(o);
  return c;
}

Config Config::from_string(const std::string& text, const std::string& source_name,
                           const std::vector<std::string>& overrides) {
  Config c;
  c.source_ = source_name;
  try {
    c.root_ = toml::parse(text, source_name);
  } catch (const toml::parse_error& e) {
    std::ostringstream msg;
    msg << "config '" << source_name << "' line " << e.source().begin.line
        << ": malformed TOML: " << e.description();
    throw ConfigError(msg.str());
  }
  for (const std::string& o : overrides) c.apply_override(o);
  return c;
}

void Config::apply_override(const std::string& assignment) {
  const auto eq = assignment.find('=');
  if (eq == std::string::npos || eq == 0)
    throw ConfigError("--set '" + assignment + "': expected section.key=value");
  const std::string key = assignment.substr(0, eq);
  const std::string value = assignment.substr(eq + 1);
  toml::table parsed;
  try {
    parsed = toml::parse("v = " + value);
  } catch (const toml::parse_error&) {
    parsed = toml::table{{"v", value}};  // a bare word: take it as a string
  }
  const std::vector<std::string> parts = split_key(key);
  toml::table* t = &root_;
  for (std::size_t i = 0; i + 1 < parts.size(); ++i) {
    if (parts[i].empty()) throw ConfigError("--set '" + assignment + "': empty key component");
    toml::node* n = t->get(parts[i]);
    if (!n) {
      t->insert(parts[i], toml::table{});
      n = t->get(parts[i]);
    }
    t = n->as_table();
    if (!t) throw ConfigError("--set '" + assignment + "': '" + parts[i] + "' is not a table");
  }
  t->insert_or_assign(parts.back(), *parsed.get("v"));
  override_origin_[key] = "--set " + assignment;
}

const toml::node* Config::find(const std::string& key) const {
  const toml::table* t = &root_;
  const std::vector<std::string> parts = split_key(key);
  for (std::size_t i = 0; i < parts.size(); ++i) {
    const toml::node* n = t->get(parts[i]);
    if (!n) return nullptr;
    if (i + 1 == parts.size()) return n;
    t = n->as_table();
    if (!t) return nullptr;
  }
  return nullptr;
}

bool Config::has(const std::string& key) const {
  known_.insert(key);
  return find(key) != nullptr;
}

std::string Config::where(const std::string& key) const {
  std::ostringstream s;
  s << "config '" << source_ << "': key '" << key << "'";
  auto o = override_origin_.find(key);
  if (o != override_origin_.end()) {
    s << " (from " << o->second << ")";
  } else if (const toml::node* n = find(key)) {
    if (n->source().begin.line > 0) s << " (line " << n->source().begin.line << ")";
  }
  return s.str();
}

std::string Config::value_text(const std::string& key) const {
  const toml::node* n = find(key);
  return n ? node_text(*n) : std::string("<missing>");
}

void Config::fail(const std::string& key, const std::string& reason) const {
  const toml::node* n = find(key);
  throw ConfigError(where(key) + (n ? " = " + value_text(key) : std::string()) + ": " + reason);
}

static bool as_number(const toml::node& n, double& out) {
  if (const auto* f = n.as_floating_point()) {
    out = f->get();
    return true;
  }
  if (const auto* i = n.as_integer()) {
    out = static_cast<double>(i->get());
    return true;
  }
  return false;
}

static std::string range_text(double min, double max, bool min_exclusive) {
  std::ostringstream s;
  s << (min_exclusive ? "(" : "[") << min << ", " << max << "]";
  return s.str();
}

// "unknown value 'cvod' (allowed: cvode, ida); did you mean 'cvode'?"
static std::string unknown_value_text(const std::string& value, const std::vector<std::string>& allowed) {
  std::string list;
  for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
  std::string text = "unknown value '" + value + "' (allowed: " + list + ")";
  const std::string best = nearest_name(value, allowed, 3);
  if (!best.empty()) text += "; did you mean '" + best + "'?";
  return text;
}

double Config::number(const std::string& key, std::optional<double> fallback, double min,
                      double max, bool min_exclusive) const {
  known_.insert(key);
  const toml::node* n = find(key);
  if (!n) {
    if (fallback) return *fallback;
    fail(key, "missing (a number in " + range_text(min, max, min_exclusive) + " is required)");
  }
  double v = 0.0;
  if (!as_number(*n, v)) fail(key, "must be a number");
  if (!std::isfinite(v)) fail(key, "must be finite");
  if (v < min || v > max || (min_exclusive && v == min))
    fail(key, "must be in " + range_text(min, max, min_exclusive));
  return v;
}

long Config::integer(const std::string& key, std::optional<long> fallback, long min, long max) const {
  known_.insert(key);
  const toml::node* n = find(key);
  if (!n) {
    if (fallback) return *fallback;
    fail(key, "missing (an integer is required)");
  }
  const auto* i = n->as_integer();
  if (!i) fail(key, "must be an integer");
  const long v = static_cast<long>(i->get());
  if (v < min || v > max) fail(key, "must be in [" + std::to_string(min) + ", " + std::to_string(max) + "]");
  return v;
}

bool Config::boolean(const std::string& key, std::optional<bool> fallback) const {
  known_.insert(key);
  const toml::node* n = find(key);
  if (!n) {
    if (fallback) return *fallback;
    fail(key, "missing (true or false is required)");
  }
  const auto* b = n->as_boolean();
  if (!b) fail(key, "must be true or false");
  return b->get();
}

std::string Config::string(const std::string& key, std::optional<std::string> fallback,
                           const std::vector<std::string>& allowed) const {
  known_.insert(key);
  const toml::node* n = find(key);
  std::string v;
  if (!n) {
    if (fallback) return *fallback;
    fail(key, "missing (a string is required)");
  }
  const auto* s = n->as_string();
  if (!s) fail(key, "must be a string");
  v = s->get();
  if (!allowed.empty() && std::find(allowed.begin(), allowed.end(), v) == allowed.end())
    fail(key, unknown_value_text(v, allowed));
  return v;
}

std::vector<double> Config::numbers(const std::string& key,
                                    std::optional<std::vector<double>> fallback, std::size_t n,
                                    double min, double max) const {
  known_.insert(key);
  const toml::node* node = find(key);
  if (!node) {
    if (fallback) return *fallback;
    fail(key, "missing (an array of " + (n ? std::to_string(n) : std::string("one or more")) +
                  " numbers is required)");
  }
  const auto* arr = node->as_array();
  if (!arr) fail(key, "must be an array of numbers");
  if ((n && arr->size() != n) || (!n && arr->empty()))
    fail(key, "must have " + (n ? std::to_string(n) : std::string("at least 1")) +
                  " elements, has " + std::to_string(arr->size()));
  std::vector<double> out;
  for (std::size_t i = 0; i < arr->size(); ++i) {
    double v = 0.0;
    if (!as_number(*arr->get(i), v)) fail(key, "element " + std::to_string(i) + " is not a number");
    if (!std::isfinite(v)) fail(key, "element " + std::to_string(i) + " must be finite");
    if (v < min || v > max)
      fail(key, "element " + std::to_string(i) + " must be in " + range_text(min, max, false));
    out.push_back(v);
  }
  return out;
}

std::vector<std::string> Config::strings(const std::string& key,
                                         std::optional<std::vector<std::string>> fallback,
                                         const std::vector<std::string>& allowed) const {
  known_.insert(key);
  const toml::node* node = find(key);
  if (!node) {
    if (fallback) return *fallback;
    fail(key, "missing (an array of strings is required)");
  }
  const auto* arr = node->as_array();
  if (!arr || arr->empty()) fail(key, "must be a non-empty array of strings");
  std::vector<std::string> out;
  for (std::size_t i = 0; i < arr->size(); ++i) {
    const auto* v = arr->get(i)->as_string();
    if (!v) fail(key, "element " + std::to_string(i) + " is not a string");
    if (!allowed.empty() && std::find(allowed.begin(), allowed.end(), v->get()) == allowed.end())
      fail(key, "element " + std::to_string(i) + ": " + unknown_value_text(v->get(), allowed));
    out.emplace_back(v->get());
  }
  return out;
}

std::vector<std::vector<double>> Config::matrix(const std::string& key, std::size_t rows,
                                                std::size_t cols, double min, double max) const {
  known_.insert(key);
  const toml::node* node = find(key);
  if (!node) fail(key, "missing (a " + std::to_string(rows) + "x" + std::to_string(cols) + " array is required)");
  const auto* arr = node->as_array();
  if (!arr || arr->size() != rows)
    fail(key, "must be an array of " + std::to_string(rows) + " rows");
  std::vector<std::vector<double>> out;
  for (std::size_t r = 0; r < rows; ++r) {
    const auto* row = arr->get(r)->as_array();
    if (!row || row->size() != cols)
      fail(key, "row " + std::to_string(r) + " must have " + std::to_string(cols) + " numbers");
    std::vector<double> vals;
    for (std::size_t c = 0; c < cols; ++c) {
      double v = 0.0;
      if (!as_number(*row->get(c), v)) fail(key, "element [" + std::to_string(r) + "][" + std::to_string(c) + "] is not a number");
      if (!std::isfinite(v) || v < min || v > max)
        fail(key, "element [" + std::to_string(r) + "][" + std::to_string(c) + "] must be finite and in " +
                      range_text(min, max, false));
      vals.push_back(v);
    }
    out.push_back(std::move(vals));
  }
  return out;
}

std::vector<std::string> Config::keys_of(const std::string& table_key) const {
  known_.insert(table_key);
  std::vector<std::string> out;
  const toml::node* n = find(table_key);
  if (!n) return out;
  const auto* t = n->as_table();
  if (!t) fail(table_key, "must be a table");
  for (const auto& [k, v] : *t) out.emplace_back(k.str());
  return out;
}

void Config::reject_unknown() const {
  std::vector<std::pair<std::string, const toml::node*>> leaves;
  collect_leaves(root_, "", leaves);
  std::vector<std::string> problems;
  for (const auto& [key, node] : leaves) {
    if (known_.count(key)) continue;
    std::string msg = "unknown key '" + key + "'";
    auto o = override_origin_.find(key);
    if (o != override_origin_.end())
      msg += " (from " + o->second + ")";
    else if (node->source().begin.line > 0)
      msg += " (line " + std::to_string(node->source().begin.line) + ")";
    msg += " = " + node_text(*node);  // file, key and value, as fail() names them
    const std::string best = nearest_name(key, std::vector<std::string>(known_.begin(), known_.end()));
    if (!best.empty()) msg += "; did you mean '" + best + "'?";
    problems.push_back(msg);
  }
  if (problems.empty()) return;
  std::string all = "config '" + source_ + "': ";
  for (std::size_t i = 0; i < problems.size(); ++i) all += (i ? "; " : "") + problems[i];
  throw ConfigError(all);
}

}  // namespace fesarm

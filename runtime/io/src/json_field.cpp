#include "afc/io/json_field.hpp"

#include <cmath>
#include <sstream>

namespace afc::io {
namespace {

// JSON has no NaN or infinity; nlohmann_json (and most writers) emit null for them.
constexpr const char* kNullNote = " (JSON cannot hold NaN or infinity: writers emit null for them)";

}  // namespace

void JsonField::fail(const std::string& reason) const {
  throw InputError(file_, path_, reason);
}

std::string JsonField::child_path(const std::string& key) const {
  return path_.empty() ? key : path_ + "." + key;
}

std::string JsonField::type_name() const {
  if (node_->is_number())
    return "a number";
  if (node_->is_string())
    return "a string";
  if (node_->is_boolean())
    return "a boolean";
  if (node_->is_array())
    return "a list";
  if (node_->is_object())
    return "a mapping";
  return "nothing";
}

bool JsonField::has(const std::string& key) const {
  return node_->is_object() && node_->contains(key) && !(*node_)[key].is_null();
}

JsonField JsonField::at(const std::string& key) const {
  if (!node_->is_object())
    fail("expected a mapping with the key '" + key + "', got " + type_name());
  auto it = node_->find(key);
  if (it == node_->end())
    throw InputError(file_, child_path(key), "missing");
  if (it->is_null())
    throw InputError(file_, child_path(key), std::string("missing: the value is null") + kNullNote);
  return JsonField(*it, file_, child_path(key));
}

std::optional<JsonField> JsonField::find(const std::string& key) const {
  if (!node_->is_object())
    fail("expected a mapping, got " + type_name());
  auto it = node_->find(key);
  if (it == node_->end() || it->is_null())
    return std::nullopt;
  return JsonField(*it, file_, child_path(key));
}

void JsonField::require_only(std::initializer_list<const char*> allowed) const {
  if (!node_->is_object())
    fail("expected a mapping, got " + type_name());
  for (auto it = node_->begin(); it != node_->end(); ++it) {
    bool known = false;
    for (const char* a : allowed)
      known = known || it.key() == a;
    if (!known) {
      std::ostringstream list;
      const char* sep = "";
      for (const char* a : allowed) {
        list << sep << a;
        sep = ", ";
      }
      throw InputError(file_, child_path(it.key()),
                       "unknown key (expected one of: " + list.str() + ")");
    }
  }
}

std::size_t JsonField::size() const {
  if (!node_->is_array())
    fail("expected a list, got " + type_name());
  return node_->size();
}

JsonField JsonField::element(std::size_t index) const {
  if (!node_->is_array())
    fail("expected a list, got " + type_name());
  if (index >= node_->size())
    fail("expected at least " + std::to_string(index + 1) + " elements");
  return JsonField((*node_)[index], file_, path_ + "[" + std::to_string(index) + "]");
}

double JsonField::number() const {
  if (node_->is_null())
    fail(std::string("expected a finite number, got null") + kNullNote);
  if (!node_->is_number())
    fail("expected a number, got " + type_name());
  const double v = node_->get<double>();
  if (!std::isfinite(v))
    fail("must be finite");
  return v;
}

double JsonField::number_at_least(double lower) const {
  const double v = number();
  if (v < lower) {
    std::ostringstream s;
    s << "must be >= " << lower << ", got " << v;
    fail(s.str());
  }
  return v;
}

double JsonField::positive() const {
  const double v = number();
  if (!(v > 0.0)) {
    std::ostringstream s;
    s << "must be > 0, got " << v;
    fail(s.str());
  }
  return v;
}

long JsonField::integer() const {
  if (!node_->is_number_integer())
    fail("expected an integer, got " + type_name());
  return node_->get<long>();
}

bool JsonField::boolean() const {
  if (!node_->is_boolean())
    fail("expected true or false, got " + type_name());
  return node_->get<bool>();
}

std::string JsonField::string() const {
  if (!node_->is_string())
    fail("expected a string, got " + type_name());
  return node_->get<std::string>();
}

std::size_t JsonField::choice(std::initializer_list<const char*> choices) const {
  const std::string value = string();
  std::size_t index = 0;
  std::ostringstream list;
  for (const char* c : choices) {
    if (value == c)
      return index;
    list << (index ? ", " : "") << c;
    ++index;
  }
  fail("'" + value + "' is not one of: " + list.str());
}

std::vector<double> JsonField::numbers() const {
  const std::size_t n = size();
  std::vector<double> out(n);
  for (std::size_t i = 0; i < n; ++i)
    out[i] = element(i).number();
  return out;
}

std::vector<long> JsonField::integers() const {
  const std::size_t n = size();
  std::vector<long> out(n);
  for (std::size_t i = 0; i < n; ++i)
    out[i] = element(i).integer();
  return out;
}

Eigen::VectorXd JsonField::vector(std::ptrdiff_t expected_size) const {
  const std::vector<double> values = numbers();
  if (expected_size >= 0 && values.size() != static_cast<std::size_t>(expected_size)) {
    fail("expected " + std::to_string(expected_size) + " numbers, got " +
         std::to_string(values.size()));
  }
  return Eigen::Map<const Eigen::VectorXd>(values.data(), static_cast<Eigen::Index>(values.size()));
}

Eigen::MatrixXd JsonField::matrix(std::ptrdiff_t rows, std::ptrdiff_t cols) const {
  const std::size_t r = size();
  if (rows >= 0 && r != static_cast<std::size_t>(rows)) {
    fail("expected " + std::to_string(rows) + " rows, got " + std::to_string(r));
  }
  if (r == 0)
    fail("expected a non-empty list of rows");
  const std::size_t c = element(0).size();
  if (cols >= 0 && c != static_cast<std::size_t>(cols)) {
    fail("expected " + std::to_string(cols) + " columns, got " + std::to_string(c));
  }
  Eigen::MatrixXd m(static_cast<Eigen::Index>(r), static_cast<Eigen::Index>(c));
  for (std::size_t i = 0; i < r; ++i) {
    const JsonField row = element(i);
    if (row.size() != c)
      row.fail("expected " + std::to_string(c) + " columns like row 0");
    for (std::size_t j = 0; j < c; ++j) {
      m(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j)) = row.element(j).number();
    }
  }
  return m;
}

nlohmann::json to_json_array(const Eigen::VectorXd& v) {
  nlohmann::json a = nlohmann::json::array();
  for (Eigen::Index i = 0; i < v.size(); ++i)
    a.push_back(v[i]);
  return a;
}

nlohmann::json to_json_rows(const Eigen::MatrixXd& m) {
  nlohmann::json rows = nlohmann::json::array();
  for (Eigen::Index i = 0; i < m.rows(); ++i)
    rows.push_back(to_json_array(m.row(i).transpose()));
  return rows;
}

}  // namespace afc::io

#include "csv_export.hpp"

#include <cstdio>
#include <filesystem>
#include <optional>
#include <set>
#include <sstream>

#include "afc/io/atomic_file.hpp"
#include "number_text.hpp"

namespace afc::cli {
namespace {

using number_text::exact;

// RFC 4180 quoting, needed only for text that holds a comma, a quote or a line break.
std::string csv_field(const std::string& text) {
  if (text.find_first_of(",\"\n\r") == std::string::npos)
    return text;
  std::string out = "\"";
  for (char c : text)
    out += c == '"' ? std::string("\"\"") : std::string(1, c);
  return out + "\"";
}

std::string scalar_text(const nlohmann::json& v) {
  if (v.is_number_integer())
    return std::to_string(v.get<long long>());
  if (v.is_number())
    return exact(v.get<double>());
  if (v.is_boolean())
    return v.get<bool>() ? "true" : "false";
  if (v.is_string())
    return csv_field(v.get<std::string>());
  return "";  // null: not written by the frozen-file writer
}

// A full-grid rule base: inputs with their fuzzy sets, and consequent matrices (h rows each)
// whose columns are the named outputs.
struct RuleBase {
  std::vector<std::string> inputs;
  const std::vector<runtime::InputPartition>* partitions = nullptr;
  std::vector<std::string> outputs;
  std::vector<const Eigen::MatrixXd*> consequents;
  std::set<std::string> written_here;  ///< parameter names that parameters.csv leaves out
};

std::vector<std::string> numbered(const std::string& stem, int count) {
  std::vector<std::string> names;
  for (int i = 1; i <= count; ++i)
    names.push_back(stem + std::to_string(i));
  return names;
}

// g1_1, g1_2, ..., gp_p: column i p + j of a p^2-column matrix.
std::vector<std::string> gain_names(int p) {
  std::vector<std::string> names;
  for (int i = 1; i <= p; ++i) {
    for (int j = 1; j <= p; ++j)
      names.push_back("g" + std::to_string(i) + "_" + std::to_string(j));
  }
  return names;
}

void add_block(RuleBase& base, const std::vector<std::string>& names, const Eigen::MatrixXd& m,
               const std::string& key) {
  base.outputs.insert(base.outputs.end(), names.begin(), names.end());
  base.consequents.push_back(&m);
  base.written_here.insert("controller." + key);
}

std::optional<RuleBase> rule_base(const io::FrozenFile& file) {
  RuleBase base;
  if (const auto* gp = std::get_if<runtime::GpRobustFnnParams>(&file.controller)) {
    base.inputs = numbered("x", gp->order);
    base.inputs.push_back("u");
    base.partitions = &gp->partitions;
    std::vector<std::string> thetas;
    for (Eigen::Index k = 0; k < gp->initial_consequents.cols(); ++k)
      thetas.push_back("theta" + std::to_string(k));
    add_block(base, thetas, gp->initial_consequents, "initial_consequents");
  } else if (const auto* mimo =
                 std::get_if<runtime::MimoRegularisedFuzzyParams>(&file.controller)) {
    base.inputs = numbered("x", static_cast<int>(mimo->partitions.size()));
    base.partitions = &mimo->partitions;
    add_block(base, numbered("f", mimo->outputs), mimo->theta_f0, "theta_f0");
    add_block(base, gain_names(mimo->outputs), mimo->theta_g0, "theta_g0");
  } else if (const auto* petri = std::get_if<runtime::HybridPetriFnnParams>(&file.controller)) {
    base.inputs = numbered("xhat", static_cast<int>(petri->partitions.size()));
    base.partitions = &petri->partitions;
    add_block(base, numbered("f", petri->outputs), petri->theta_f0, "theta_f0");
    add_block(base, gain_names(petri->outputs), petri->theta_g0, "theta_g0");
    add_block(base, numbered("d", petri->outputs), petri->theta_d0, "theta_d0");
  } else {
    return std::nullopt;  // interval type-2 channels (seed 001), seed 003's network: no one grid
  }
  for (std::size_t j = 0; j < base.partitions->size(); ++j) {
    const std::string at = "controller.memberships.inputs[" + std::to_string(j) + "].";
    base.written_here.insert(at + "centres");
    base.written_here.insert(at + "widths");
  }
  return base;
}

std::string rules_csv(const RuleBase& base) {
  std::ostringstream out;
  out << "rule";
  for (const auto& name : base.inputs)
    out << "," << name << "_set," << name << "_centre," << name << "_width";
  for (const auto& name : base.outputs)
    out << "," << name;
  out << "\n";
  const auto& partitions = *base.partitions;
  std::size_t rules = 1;
  for (const auto& p : partitions)
    rules *= p.centres.size();
  // Rule i has grid index (i_1, ..., i_N) with the first input varying slowest (GridBasis).
  std::vector<std::size_t> index(partitions.size(), 0);
  for (std::size_t i = 0; i < rules; ++i) {
    out << i;
    for (std::size_t j = 0; j < partitions.size(); ++j) {
      out << "," << index[j] << "," << exact(partitions[j].centres[index[j]]) << ","
          << exact(partitions[j].widths[index[j]]);
    }
    for (const Eigen::MatrixXd* m : base.consequents) {
      for (Eigen::Index k = 0; k < m->cols(); ++k)
        out << "," << exact((*m)(static_cast<Eigen::Index>(i), k));
    }
    out << "\n";
    for (std::size_t j = partitions.size(); j-- > 0;) {
      if (++index[j] < partitions[j].centres.size())
        break;
      index[j] = 0;
    }
  }
  return out.str();
}

bool is_scalar(const nlohmann::json& v) {
  return v.is_number() || v.is_boolean() || v.is_string();
}

bool all_of(const nlohmann::json& array, bool (*test)(const nlohmann::json&)) {
  for (const auto& e : array) {
    if (!test(e))
      return false;
  }
  return true;
}

bool is_scalar_list(const nlohmann::json& v) {
  return v.is_array() && all_of(v, is_scalar);
}

// name,row,column,value rows of `v` under `name`: scalars at (0, 0), lists of scalars by row,
// lists of lists of scalars by row and column; objects and lists of anything else recurse with
// ".key" and "[i]" appended to the name. Empty lists have no entries and write nothing.
void flatten(const nlohmann::json& v, const std::string& name, const std::set<std::string>& skip,
             std::ostringstream& out) {
  if (skip.count(name) != 0)
    return;
  if (v.is_object()) {
    for (auto it = v.begin(); it != v.end(); ++it)
      flatten(it.value(), name.empty() ? it.key() : name + "." + it.key(), skip, out);
  } else if (is_scalar_list(v)) {
    for (std::size_t i = 0; i < v.size(); ++i)
      out << name << "," << i << ",0," << scalar_text(v[i]) << "\n";
  } else if (v.is_array() && all_of(v, is_scalar_list)) {
    for (std::size_t i = 0; i < v.size(); ++i) {
      for (std::size_t j = 0; j < v[i].size(); ++j)
        out << name << "," << i << "," << j << "," << scalar_text(v[i][j]) << "\n";
    }
  } else if (v.is_array()) {
    for (std::size_t i = 0; i < v.size(); ++i)
      flatten(v[i], name + "[" + std::to_string(i) + "]", skip, out);
  } else if (is_scalar(v)) {
    out << name << ",0,0," << scalar_text(v) << "\n";
  }
}

}  // namespace

std::vector<CsvTable> csv_tables(const io::FrozenFile& frozen) {
  std::vector<CsvTable> tables;
  const std::optional<RuleBase> base = rule_base(frozen);
  if (base)
    tables.push_back({"rules.csv", rules_csv(*base)});
  const nlohmann::json json = io::to_json(frozen);
  std::ostringstream out;
  out << "name,row,column,value\n";
  const std::set<std::string> skip = base ? base->written_here : std::set<std::string>{};
  for (const char* section : {"scheme", "sample_time", "dimensions", "controller", "certificate"})
    flatten(json.at(section), section, skip, out);
  tables.push_back({"parameters.csv", out.str()});
  return tables;
}

std::vector<std::string> write_csv_tables(const io::FrozenFile& frozen, const std::string& source,
                                          const std::string& out) {
  namespace fs = std::filesystem;
  if (out.empty())
    throw io::InputError(source, "--out", "give the directory to write the tables into");
  std::error_code error;
  if (fs::exists(out, error) && !fs::is_directory(out, error))
    throw io::InputError(source, "--out", "'" + out + "' exists and is not a directory");
  fs::create_directories(out, error);
  if (error) {
    throw io::InputError(source, "--out",
                         "cannot create the directory '" + out + "': " + error.message());
  }
  std::vector<std::string> written;
  for (const CsvTable& table : csv_tables(frozen)) {
    const std::string path = (fs::path(out) / table.file_name).string();
    io::write_file_atomically(path, table.text);
    written.push_back(path);
  }
  return written;
}

}  // namespace afc::cli

// `afc export --format csv`: the tables parse back to the loaded frozen file's parameters, to the
// last bit (17 significant digits), for every scheme; --out must be a directory.
#include <gtest/gtest.h>

#include <cstdlib>
#include <map>
#include <sstream>

#include "afc/examples/paper_parameters.hpp"
#include "afc/io/frozen_file.hpp"
#include "test_support.hpp"

namespace afc {
namespace {

using Row = std::vector<std::string>;

std::vector<Row> read_csv(const std::filesystem::path& path) {
  std::vector<Row> rows;
  std::istringstream in(test::read_text(path));
  std::string line;
  while (std::getline(in, line)) {
    Row row;
    std::string field;
    std::istringstream cells(line);
    while (std::getline(cells, field, ','))
      row.push_back(field);
    rows.push_back(row);
  }
  return rows;
}

double number(const std::string& text) {
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  EXPECT_EQ(*end, '\0') << text;
  return v;
}

// parameters.csv as name -> (row, column) -> value text.
using Parameters = std::map<std::string, std::map<std::pair<int, int>, std::string>>;

Parameters read_parameters(const std::filesystem::path& path) {
  const std::vector<Row> rows = read_csv(path);
  EXPECT_EQ(rows.at(0), (Row{"name", "row", "column", "value"}));
  Parameters out;
  for (std::size_t k = 1; k < rows.size(); ++k) {
    EXPECT_EQ(rows[k].size(), 4u) << k;
    out[rows[k][0]][{std::stoi(rows[k][1]), std::stoi(rows[k][2])}] = rows[k][3];
  }
  return out;
}

double at(const Parameters& p, const std::string& name, int row = 0, int column = 0) {
  const auto entry = p.find(name);
  if (entry == p.end()) {
    ADD_FAILURE() << "parameters.csv has no " << name;
    return std::nan("");
  }
  const auto cell = entry->second.find({row, column});
  if (cell == entry->second.end()) {
    ADD_FAILURE() << name << " has no entry (" << row << ", " << column << ")";
    return std::nan("");
  }
  return number(cell->second);
}

// Every entry of `m` at name (i, j); a vector is a one-column matrix.
void expect_matrix(const Parameters& p, const std::string& name, const Eigen::MatrixXd& m) {
  for (Eigen::Index i = 0; i < m.rows(); ++i) {
    for (Eigen::Index j = 0; j < m.cols(); ++j)
      EXPECT_EQ(at(p, name, static_cast<int>(i), static_cast<int>(j)), m(i, j)) << name;
  }
  EXPECT_EQ(p.at(name).size(), static_cast<std::size_t>(m.size())) << name;
}

// rules.csv against the partitions (first input slowest) and the consequent matrices side by side.
void expect_rules(const std::filesystem::path& path,
                  const std::vector<runtime::InputPartition>& partitions,
                  const std::vector<Eigen::MatrixXd>& consequents) {
  const std::vector<Row> rows = read_csv(path);
  std::size_t rules = 1, outputs = 0;
  for (const auto& part : partitions)
    rules *= part.centres.size();
  for (const auto& m : consequents)
    outputs += static_cast<std::size_t>(m.cols());
  ASSERT_EQ(rows.size(), rules + 1);
  const std::size_t width = 1 + 3 * partitions.size() + outputs;
  ASSERT_EQ(rows[0].size(), width);
  EXPECT_EQ(rows[0][0], "rule");
  for (std::size_t i = 0; i < rules; ++i) {
    const Row& row = rows[i + 1];
    ASSERT_EQ(row.size(), width) << "rule " << i;
    EXPECT_EQ(std::stoul(row[0]), i);
    std::size_t grid_index = 0;
    for (std::size_t j = 0; j < partitions.size(); ++j) {
      const std::size_t set = std::stoul(row[1 + 3 * j]);
      ASSERT_LT(set, partitions[j].centres.size());
      grid_index = grid_index * partitions[j].centres.size() + set;
      EXPECT_EQ(number(row[2 + 3 * j]), partitions[j].centres[set]);
      EXPECT_EQ(number(row[3 + 3 * j]), partitions[j].widths[set]);
    }
    EXPECT_EQ(grid_index, i);  // i = ((i_1 M_2 + i_2) M_3 + i_3) ... (GridBasis)
    std::size_t column = 1 + 3 * partitions.size();
    for (const auto& m : consequents) {
      for (Eigen::Index k = 0; k < m.cols(); ++k)
        EXPECT_EQ(number(row[column++]), m(static_cast<Eigen::Index>(i), k));
    }
  }
}

struct Exported {
  io::FrozenFile frozen;  ///< loaded back from the file that was exported
  std::filesystem::path dir;
};

Exported export_csv(const test::ScratchDir& scratch, const io::FrozenFile& file,
                    const std::string& name) {
  const auto params = scratch.path() / (name + ".afc.json");
  io::save_frozen_file(params.string(), file);
  const auto dir = scratch.path() / (name + "-tables");
  const test::CommandResult r = test::run_afc(
      "export '" + params.string() + "' --format csv --out '" + dir.string() + "'", scratch);
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("wrote " + (dir / "parameters.csv").string()), std::string::npos) << r.out;
  return {io::load_frozen_file(params.string()), dir};
}

TEST(CsvExport, GpRobustFnnTablesReproduceTheParameters) {
  test::ScratchDir scratch("csv-gp");
  const io::FrozenFile base =
      io::load_frozen_file(test::source_path("tests/bad_input/base/gp_robust_fnn.afc.json"));
  const Exported e = export_csv(scratch, base, "gp");
  const auto& c = io::parameters<runtime::GpRobustFnnParams>(e.frozen);
  expect_rules(e.dir / "rules.csv", c.partitions, {c.initial_consequents});
  const std::vector<Row> rules = read_csv(e.dir / "rules.csv");
  EXPECT_EQ(rules[0][1], "x1_set");
  EXPECT_EQ(rules[0][2], "x1_centre");
  EXPECT_EQ(rules[0].back(), "theta" + std::to_string(c.order + 1));

  const Parameters p = read_parameters(e.dir / "parameters.csv");
  EXPECT_EQ(p.at("scheme").at({0, 0}), "gp_robust_fnn");
  EXPECT_EQ(at(p, "sample_time"), c.sample_time);
  expect_matrix(p, "controller.kappa", c.kappa);
  expect_matrix(p, "controller.P", c.lyapunov_p);
  expect_matrix(p, "controller.Q", c.lyapunov_q);
  expect_matrix(p, "controller.adaptation.radii", c.radii);
  EXPECT_EQ(at(p, "controller.adaptation.learning_rate"), c.learning_rate);
  EXPECT_EQ(at(p, "controller.adaptation.zeta"), c.zeta);
  EXPECT_EQ(at(p, "controller.robust.switching_gain"), c.switching_gain);
  EXPECT_EQ(at(p, "controller.robust.boundary_layer"), c.boundary_layer);
  EXPECT_EQ(at(p, "controller.b_hat.floor"), c.b_hat_floor);
  const auto& certificate = std::get<io::Certificate>(e.frozen.certificate);
  EXPECT_EQ(at(p, "certificate.p_min_eigenvalue"), certificate.p_min_eigenvalue);
  // What rules.csv holds is not repeated here.
  EXPECT_EQ(p.count("controller.initial_consequents"), 0u);
  EXPECT_EQ(p.count("controller.memberships.inputs[0].centres"), 0u);
}

TEST(CsvExport, MimoAndPetriRuleBasesAndTheGainsOfEveryScheme) {
  test::ScratchDir scratch("csv-schemes");
  {
    const Exported e = export_csv(scratch, io::freeze(examples::seed004_params(20.0)), "mimo");
    const auto& c = io::parameters<runtime::MimoRegularisedFuzzyParams>(e.frozen);
    expect_rules(e.dir / "rules.csv", c.partitions, {c.theta_f0, c.theta_g0});
    const Parameters p = read_parameters(e.dir / "parameters.csv");
    expect_matrix(p, "controller.lambda", c.lambda);
    expect_matrix(p, "controller.k0", c.k0);
    expect_matrix(p, "controller.epsbar_g", c.epsbar_g);
    EXPECT_EQ(at(p, "controller.eps0"), c.eps0);
    EXPECT_EQ(at(p, "controller.input_bound"), c.input_bound);
  }
  {
    const Exported e =
        export_csv(scratch, io::freeze(examples::seed002_case1_params(0.3)), "petri");
    const auto& c = io::parameters<runtime::HybridPetriFnnParams>(e.frozen);
    expect_rules(e.dir / "rules.csv", c.partitions, {c.theta_f0, c.theta_g0, c.theta_d0});
    const Parameters p = read_parameters(e.dir / "parameters.csv");
    expect_matrix(p, "controller.kc", c.kc);
    expect_matrix(p, "controller.ko", c.ko);
    expect_matrix(p, "controller.initial_estimate", c.initial_estimate);
    EXPECT_EQ(at(p, "controller.band_f.radius"), c.band_f.radius);
  }
  {
    const io::FrozenFile base =
        io::load_frozen_file(test::source_path("tests/bad_input/base/observer_it2_fnn.afc.json"));
    const Exported e = export_csv(scratch, base, "observer");
    EXPECT_FALSE(std::filesystem::exists(e.dir / "rules.csv"));  // interval type-2 channels
    const auto& c = io::parameters<runtime::ObserverIt2FnnParams>(e.frozen);
    const Parameters p = read_parameters(e.dir / "parameters.csv");
    expect_matrix(p, "controller.Pc", c.pc);
    expect_matrix(p, "controller.Po", c.po);
    expect_matrix(p, "controller.channels[0].theta_f0", c.channels[0].theta_f0);
    expect_matrix(p, "certificate.Qc",
                  std::get<io::ObserverIt2FnnCertificate>(e.frozen.certificate).qc);
  }
  {
    const Exported e = export_csv(scratch, io::freeze(examples::seed003_params(0.5, 1e-4)), "hinf");
    EXPECT_FALSE(std::filesystem::exists(e.dir / "rules.csv"));
    const auto& c = io::parameters<runtime::HInfinityTrackingParams>(e.frozen);
    const Parameters p = read_parameters(e.dir / "parameters.csv");
    expect_matrix(p, "controller.feedback", c.feedback);
    expect_matrix(p, "controller.bt_p", c.bt_p);
    expect_matrix(p, "controller.gamma", c.gamma);
    EXPECT_EQ(at(p, "controller.rho"), c.rho);
  }
}

TEST(CsvExport, OutMustBeADirectory) {
  test::ScratchDir scratch("csv-out");
  const std::string params = test::source_path("tests/bad_input/base/gp_robust_fnn.afc.json");
  const auto file = scratch.path() / "taken.txt";
  test::write_text(file, "not a directory\n");
  const test::CommandResult r =
      test::run_afc("export '" + params + "' --format csv --out '" + file.string() + "'", scratch);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("error: " + params + ": --out: '" + file.string() +
                       "' exists and is not a directory"),
            std::string::npos)
      << r.err;
  EXPECT_EQ(test::read_text(file), "not a directory\n");
  const test::CommandResult missing =
      test::run_afc("export '" + params + "' --format csv", scratch);
  EXPECT_EQ(missing.exit_code, 2);
  EXPECT_NE(missing.err.find("--out: give the directory"), std::string::npos) << missing.err;
}

}  // namespace
}  // namespace afc

#include "study/tradeoff.h"

#include <gtest/gtest.h>

#include <cctype>
#include <fstream>
#include <sstream>

#include "tests/fixture.h"

namespace hush {
namespace {

struct Row {
  double beta, v, success, low, high, length, cbar, objective;
  std::string start;
};

std::vector<Row> ReadCsv(const std::filesystem::path& path) {
  std::ifstream in(path);
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line.substr(0, 11), "beta,start,");
  std::vector<Row> rows;
  while (std::getline(in, line)) {
    std::istringstream fields(line);
    std::string cell[9];
    for (auto& c : cell) std::getline(fields, c, ',');
    rows.push_back({std::stod(cell[0]), std::stod(cell[2]), std::stod(cell[3]), std::stod(cell[4]),
                    std::stod(cell[5]), std::stod(cell[6]), std::stod(cell[7]), std::stod(cell[8]),
                    cell[1]});
  }
  return rows;
}

TEST(Tradeoff, HigherBetaLowerCorrelationOnThePaperMap) {
  testing::TempDir dir;
  TradeoffOptions options;
  WorldSpec world;
  world = LoadWorld(testing::WorldPath("paper_two_agent"));
  options.out = dir.path() / "sweep";
  options.betas = {0.05, 0.1, 0.2, 0.4, 0.8};
  world.evaluation.episodes = 2000;
  RunTradeoff(world, options);
  const std::vector<Row> rows = ReadCsv(options.out / "tradeoff.csv");
  ASSERT_EQ(rows.size(), options.betas.size());
  for (size_t k = 1; k < rows.size(); ++k) {
    EXPECT_LE(rows[k].cbar, rows[k - 1].cbar + 1e-6) << "beta " << rows[k].beta;
  }
  for (const Row& r : rows) {
    EXPECT_LE(r.low, r.success);
    EXPECT_GE(r.high, r.success);
  }
  std::ifstream dat(options.out / "tradeoff.dat");
  std::string comment, header;
  std::getline(dat, comment);
  std::getline(dat, header);
  EXPECT_EQ(header, "beta v_full success_no_comm ci_low ci_high expected_length cbar objective");
  // The curve as a picture, and numbers a reader can read (no 17-digit floats).
  EXPECT_GT(std::filesystem::file_size(options.out / "tradeoff.png"), 10000u);
  std::ifstream csv(options.out / "tradeoff.csv");
  std::string line;
  std::getline(csv, line);  // header
  while (std::getline(csv, line)) {
    std::size_t digits = 0;
    for (const char c : line) {
      digits = std::isdigit(static_cast<unsigned char>(c)) ? digits + 1 : 0;
      EXPECT_LE(digits, 8u) << line;
    }
  }
}

TEST(Tradeoff, ContainsThePapersPointWithThePapersStart) {
  testing::TempDir dir;
  TradeoffOptions options;
  WorldSpec world;
  world = LoadWorld(testing::WorldPath("paper_two_agent"));
  options.out = dir.path() / "paper";
  options.betas = {0.4};
  world.evaluation.episodes = 2000;
  world.synthesis.multistart = false;
  RunTradeoff(world, options);
  const std::vector<Row> rows = ReadCsv(options.out / "tradeoff.csv");
  ASSERT_EQ(rows.size(), 1u);
  EXPECT_EQ(rows[0].start, "entropy");
  EXPECT_NEAR(rows[0].cbar, 2.44, 0.01);
  EXPECT_NEAR(rows[0].v, 0.964, 0.005);
}

}  // namespace
}  // namespace hush

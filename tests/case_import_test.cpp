// wadc import: the MATLAB data reader, the PST and MATPOWER importers and the case writer.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <map>
#include <numbers>
#include <sstream>

#include "core/analysis/coherency.hpp"
#include "core/analysis/linear_model.hpp"
#include "core/analysis/power_flow.hpp"
#include "core/control_step.hpp"
#include "core/error.hpp"
#include "core/io/case.hpp"
#include "core/io/case_import.hpp"
#include "core/io/case_writer.hpp"
#include "core/io/matlab_data.hpp"
#include "tests/test_paths.hpp"

namespace wadc {
namespace {

using test::SourcePath;
using ::testing::AllOf;
using ::testing::HasSubstr;

std::string Data16m() { return SourcePath("tests/data/pst/data16m.m"); }
std::string Case39() { return SourcePath("tests/data/matpower/case39.m"); }
std::string Case9() { return SourcePath("tests/data/matpower/case9.m"); }

// The case as `wadc import` writes it and LoadCase reads it back.
Case WrittenAndRead(const ImportedCase& imported) {
  return ParseCase(CaseYaml(imported.grid, imported.header, imported.notes), "imported.yaml");
}

// Equal up to the last digits the conversion to the system base leaves (x * 100/200).
void ExpectNear(double a, double b, const std::string& what) {
  EXPECT_NEAR(a, b, 1e-12 * std::max(1.0, std::abs(b))) << what;
}

void ExpectSameExciter(const DataExciter& a, const DataExciter& b, const std::string& who) {
  EXPECT_EQ(a.type, b.type) << who;
  const double DataExciter::*fields[] = {
      &DataExciter::tr_s,   &DataExciter::ka, &DataExciter::ta_s, &DataExciter::vr_max,
      &DataExciter::vr_min, &DataExciter::ke, &DataExciter::te_s, &DataExciter::e1,
      &DataExciter::se1,    &DataExciter::e2, &DataExciter::se2,  &DataExciter::kf,
      &DataExciter::tf_s};
  for (auto f : fields) ExpectNear(a.*f, b.*f, who + " data_exciter");
}

void ExpectSameGenerator(const Generator& a, const Generator& b) {
  EXPECT_EQ(a.id, b.id);
  EXPECT_EQ(a.bus, b.bus) << a.id;
  EXPECT_EQ(a.has_dynamics, b.has_dynamics) << a.id;
  const double Generator::*fields[] = {&Generator::mva_base_data,
                                       &Generator::xl,
                                       &Generator::ra,
                                       &Generator::xd,
                                       &Generator::xd_prime,
                                       &Generator::xd_second,
                                       &Generator::td0_prime_s,
                                       &Generator::td0_second_s,
                                       &Generator::xq,
                                       &Generator::xq_prime,
                                       &Generator::xq_second,
                                       &Generator::tq0_prime_s,
                                       &Generator::tq0_second_s,
                                       &Generator::h_s,
                                       &Generator::d_pu};
  for (auto f : fields) ExpectNear(a.*f, b.*f, a.id);
  ExpectNear(a.exciter.ka, b.exciter.ka, a.id + " exciter");
  ExpectNear(a.exciter.ta_s, b.exciter.ta_s, a.id + " exciter");
  ExpectSameExciter(a.data_exciter, b.data_exciter, a.id);
}

// Network and machines field for field (areas, graph and VSCs are the paper's additions).
void ExpectSameGrid(const Case& a, const Case& b) {
  EXPECT_EQ(a.base_mva, b.base_mva);
  EXPECT_EQ(a.frequency_hz, b.frequency_hz);
  ASSERT_EQ(a.buses.size(), b.buses.size());
  for (std::size_t i = 0; i < a.buses.size(); ++i) {
    const Bus &x = a.buses[i], &y = b.buses[i];
    const std::string who = "bus " + std::to_string(y.id);
    EXPECT_EQ(x.id, y.id);
    EXPECT_EQ(x.area, y.area) << who;
    EXPECT_EQ(x.type, y.type) << who;
    for (auto f : {&Bus::vm, &Bus::va_deg, &Bus::p_gen, &Bus::p_load, &Bus::q_load, &Bus::g_shunt,
                   &Bus::b_shunt}) {
      ExpectNear(x.*f, y.*f, who);
    }
  }
  ASSERT_EQ(a.branches.size(), b.branches.size());
  for (std::size_t i = 0; i < a.branches.size(); ++i) {
    const Branch &x = a.branches[i], &y = b.branches[i];
    const std::string who = "branch " + std::to_string(i + 1);
    EXPECT_EQ(x.from, y.from) << who;
    EXPECT_EQ(x.to, y.to) << who;
    EXPECT_EQ(x.circuit, y.circuit) << who;
    for (auto f : {&Branch::r, &Branch::x, &Branch::b, &Branch::tap, &Branch::shift_deg}) {
      ExpectNear(x.*f, y.*f, who);
    }
  }
  ASSERT_EQ(a.generators.size(), b.generators.size());
  for (std::size_t g = 0; g < a.generators.size(); ++g) {
    ExpectSameGenerator(a.generators[g], b.generators[g]);
  }
}

struct Renumbering {
  std::map<int, int> paper_bus;  // PST bus -> paper bus
  std::map<int, int> area;       // paper bus -> area
};

Renumbering ReadBusNumbering(const std::string& path) {
  std::ifstream in(path);
  std::string line;
  std::getline(in, line);  // paper_bus,pst_bus,area,generator
  Renumbering r;
  while (std::getline(in, line)) {
    std::istringstream row(line);
    std::string paper, pst, area;
    std::getline(row, paper, ',');
    std::getline(row, pst, ',');
    std::getline(row, area, ',');
    r.paper_bus[std::stoi(pst)] = std::stoi(paper);
    r.area[std::stoi(paper)] = std::stoi(area);
  }
  return r;
}

Case InPapersNumbering(Case c, const Renumbering& map) {
  for (Bus& b : c.buses) {
    b.id = map.paper_bus.at(b.id);
    b.area = map.area.at(b.id);
  }
  std::sort(c.buses.begin(), c.buses.end(), [](const Bus& a, const Bus& b) { return a.id < b.id; });
  for (Branch& br : c.branches) {
    br.from = map.paper_bus.at(br.from);
    br.to = map.paper_bus.at(br.to);
  }
  for (Generator& g : c.generators) g.bus = map.paper_bus.at(g.bus);
  return c;
}

TEST(PstImport, Data16mIsIeee68InThePapersNumbering) {
  const Case imported = WrittenAndRead(ImportPstCase(Data16m()));
  const Renumbering map = ReadBusNumbering(SourcePath("tests/data/pst/bus_numbering.csv"));
  ASSERT_EQ(map.paper_bus.size(), imported.buses.size());
  ExpectSameGrid(InPapersNumbering(imported, map), LoadCase(test::Ieee68()));
}

TEST(PstImport, KeepsTheSourceBusNumbers) {
  const Case c = WrittenAndRead(ImportPstCase(Data16m()));
  EXPECT_EQ(c.buses.size(), 68u);
  EXPECT_EQ(c.branches.size(), 86u);
  ASSERT_EQ(c.generators.size(), 16u);
  for (int k = 1; k <= 16; ++k) EXPECT_EQ(c.generators[k - 1].bus, 52 + k);  // PST: Gk at 52+k
  EXPECT_EQ(c.buses[c.BusIndex(65)].type, BusType::kSlack);
  // The data's machine base is 200 MVA for G13: reactances halve, H doubles on 100 MVA.
  EXPECT_DOUBLE_EQ(c.generators[12].xd, 0.0296 * 0.5);
  EXPECT_DOUBLE_EQ(c.generators[12].h_s, 248.0 * 2.0);
  // The power flow in PST's numbers gives the 68-bus operating point bus for bus.
  const Renumbering map = ReadBusNumbering(SourcePath("tests/data/pst/bus_numbering.csv"));
  const Case paper = LoadCase(test::Ieee68());
  Case without_vscs = paper;
  without_vscs.vscs.clear();
  const PowerFlowResult ours = SolvePowerFlow(c), theirs = SolvePowerFlow(without_vscs);
  for (std::size_t i = 0; i < c.buses.size(); ++i) {
    const int j = paper.BusIndex(map.paper_bus.at(c.buses[i].id));
    EXPECT_NEAR(ours.vm(i), theirs.vm(j), 1e-10) << c.buses[i].id;
    EXPECT_NEAR(ours.va_rad(i), theirs.va_rad(j), 1e-10) << c.buses[i].id;
  }
}

TEST(PstImport, NamesWhatItLeavesOut) {
  const ImportedCase imported = ImportPstCase(Data16m());
  std::string notes;
  for (const auto& n : imported.notes) notes += n + "\n";
  EXPECT_THAT(notes, AllOf(HasSubstr("pss_con"), HasSubstr("sw_con"), HasSubstr("exc_con1")));
}

TEST(CaseWriter, RoundTripsTheShippedCase) {
  const Case c = LoadCase(test::Ieee68());
  const Case again = ParseCase(CaseYaml(c, {"round trip"}), "again.yaml");
  ExpectSameGrid(again, c);
  ASSERT_EQ(again.vscs.size(), c.vscs.size());
  EXPECT_EQ(again.communication, c.communication);
  EXPECT_EQ(again.areas.size(), c.areas.size());
}

// The shipped two-area case is d2a_det1.m's import with its two slow-coherent groups as
// areas (Kundur's areas: G1, G2 against G3, G4).
TEST(PstImport, D2aDet1IsTheShippedTwoAreaCase) {
  const Case imported = WrittenAndRead(ImportPstCase(SourcePath("tests/data/pst/d2a_det1.m")));
  const CoherentGroups groups = SlowCoherency(imported, SolvePowerFlow(imported), 2);
  const Case with_areas = WithCoherentAreas(imported, groups);
  const Case shipped = LoadCase(SourcePath("scenarios/cases/two-area.yaml"));
  ExpectSameGrid(with_areas, shipped);
  EXPECT_EQ(with_areas.communication, shipped.communication);
  ASSERT_EQ(with_areas.areas.size(), 2u);
  EXPECT_EQ(shipped.AreaOfGenerator(0), shipped.AreaOfGenerator(1));
  EXPECT_EQ(shipped.AreaOfGenerator(2), shipped.AreaOfGenerator(3));
  EXPECT_NE(shipped.AreaOfGenerator(0), shipped.AreaOfGenerator(2));
}

// d2a_det1.m's bus V and angle are its solved power flow to the 4 decimals it gives.
TEST(PstImport, TwoAreaPowerFlowMatchesTheFilesSolution) {
  const Case c = LoadCase(SourcePath("scenarios/cases/two-area.yaml"));
  const PowerFlowResult pf = SolvePowerFlow(c);
  const MatlabData data = MatlabData::LoadFile(SourcePath("tests/data/pst/d2a_det1.m"));
  const MatlabMatrix& bus = data.Matrix("bus");
  for (std::size_t r = 0; r < bus.rows.size(); ++r) {
    const int i = c.BusIndex(static_cast<int>(bus.rows[r][0]));
    EXPECT_NEAR(pf.vm(i), bus.rows[r][1], 5e-5) << bus.rows[r][0];
    EXPECT_NEAR(pf.va_rad(i) * 180.0 / std::numbers::pi, bus.rows[r][2], 5e-5) << bus.rows[r][0];
  }
}

// ------------------------------------------------------------------ MATLAB syntax

MatlabData Parsed(const std::string& text) { return MatlabData::Parse(text, "data.m"); }

TEST(MatlabData, ReadsMatrixSyntax) {
  const MatlabData d = Parsed(
      "% a comment line\n"
      "disp('50% of the data')  % a string holding a percent sign\n"
      "m = [ 1  2.5, -3 ;  % rows end at ';'\n"
      "      4 .5 -6e-1\n"
      "\n"
      "      7. ...   continued: this is a comment\n"
      "        8 +9];\n"
      "%{\n"
      "x = [1 2];\n"
      "%}\n"
      "s.version = '2';\n"
      "k = 100;\n");
  const MatlabMatrix& m = d.Matrix("m");
  ASSERT_EQ(m.rows.size(), 3u);
  EXPECT_EQ(m.rows[0], (std::vector<double>{1, 2.5, -3}));
  EXPECT_EQ(m.rows[1], (std::vector<double>{4, 0.5, -0.6}));
  EXPECT_EQ(m.rows[2], (std::vector<double>{7, 8, 9}));
  EXPECT_EQ(m.row_lines, (std::vector<int>{3, 4, 6}));
  EXPECT_FALSE(d.HasMatrix("x"));  // inside the block comment
  EXPECT_EQ(d.String("s.version"), "2");
  EXPECT_EQ(d.Scalar("k"), 100.0);
}

TEST(MatlabData, AppliesColumnScalingAndRefusesWhatItCannotEvaluate) {
  const MatlabData d = Parsed(
      "bus = [1 200 300; 2 400 500];\n"
      "bus(:,2:3) = bus(:,2:3)/100;  % MVA to pu\n"
      "mac = [1 2];\n"
      "mac(2,1) = 5;\n"
      "z = zeros(3,1);\n");
  EXPECT_EQ(d.Matrix("bus").rows[1], (std::vector<double>{2, 4, 5}));
  EXPECT_THAT([&] { d.Matrix("mac"); },
              ::testing::ThrowsMessage<InputError>(AllOf(HasSubstr("data.m:4"), HasSubstr("mac"))));
  EXPECT_THAT([&] { d.Matrix("z"); },
              ::testing::ThrowsMessage<InputError>(HasSubstr("does not evaluate")));
}

void ExpectParseError(const std::string& text, const std::vector<std::string>& parts) {
  try {
    Parsed(text).Matrix("m");
    ADD_FAILURE() << "accepted: " << text;
  } catch (const InputError& e) {
    for (const auto& p : parts) EXPECT_THAT(e.what(), HasSubstr(p)) << text;
  }
}

// A matrix that is no plain data is an error for the reader that needs it, not for the file.
TEST(MatlabData, SyntaxErrorsNameFileAndLine) {
  EXPECT_NO_THROW(Parsed("r = [1:10]';\nm = [1 2];\n").Matrix("m"));
  ExpectParseError("\nm = [1 2;\n 3];\n", {"data.m:3", "row 2 has 1 columns, row 1 has 2"});
  ExpectParseError("m = [1 2\n", {"data.m:1", "not closed by ']'"});
  ExpectParseError("\n\nm = [1 pi];\n", {"data.m:3", "expected a number, got 'pi'"});
  ExpectParseError("m = [1 1e999];\n", {"data.m:1", "not a finite double"});
  ExpectParseError("disp('open\n", {"data.m:1", "string"});
  ExpectParseError("%{\nnever closed\n", {"data.m:1", "block comment"});
}

// ------------------------------------------------------------------ PST errors

// data16m.m with one text replaced, written beside the test's other files.
std::string Data16mWith(const std::string& from, const std::string& to) {
  std::string text = test::ReadFile(Data16m());
  const auto at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  text.replace(at, from.size(), to);
  return test::TempForThisTest("data16m.m", text);
}

void ExpectImportError(const std::string& file, const std::vector<std::string>& parts) {
  try {
    ImportPstCase(file);
    ADD_FAILURE() << "accepted " << file;
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr(file));
    for (const auto& p : parts) EXPECT_THAT(e.what(), HasSubstr(p));
  }
}

TEST(PstImport, BadDataNameFileLineMatrixAndField) {
  ExpectImportError(Data16mWith("65 1.011   0.00  35.91   0.00   0.00   0.00    0.00 0.00  1",
                                "65 1.011   0.00  35.91   0.00   0.00   0.00    0.00 0.00  7"),
                    {":90:", "bus row 65 column 10 (bus type)", "expected 1 (swing)"});
  ExpectImportError(Data16mWith("\t 1  27  0.032", "\t 1  99  0.032"),
                    {"line row 86 column 2 (to bus)", "expected a bus of the bus matrix"});
  ExpectImportError(Data16mWith("1 53  100 0.0125", "1 53  0 0.0125"),
                    {"mac_con row 1 column 3 (machine base MVA)", "positive"});
  ExpectImportError(Data16mWith("10.2  0.05 0.069", "10.2  0 0.069"),
                    {"mac_con row 1 column 10 (T\"_do)", "subtransient"});
  ExpectImportError(Data16mWith("0 9 0.01 200.0  0 ", "2 9 0.01 200.0  0 "),
                    {"exc_con row 9 column 1 (exciter type)", "type 2"});
  ExpectImportError(Data16mWith("mac_con = [", "mac = ["), {"no matrix 'mac_con'"});
}

// ------------------------------------------------------------------ MATPOWER

TEST(MatpowerImport, Case39PowerFlowMatchesTheRecordedSolution) {
  Case c = WrittenAndRead(ImportMatpowerCase(Case39()));
  EXPECT_EQ(c.buses.size(), 39u);
  EXPECT_EQ(c.branches.size(), 46u);
  EXPECT_EQ(c.generators.size(), 10u);
  EXPECT_EQ(c.areas.size(), 3u);
  for (Bus& b : c.buses) {
    if (b.type == BusType::kPQ) b.vm = 1.0;  // a flat start, not the recorded answer
  }
  const PowerFlowResult pf = SolvePowerFlow(c);
  const RecordedVoltages recorded = MatpowerRecordedVoltages(Case39());
  // The file records Vm and Va to 8 significant digits (5e-8 pu, 5e-7 deg at most).
  for (std::size_t k = 0; k < recorded.bus.size(); ++k) {
    const int i = c.BusIndex(recorded.bus[k]);
    EXPECT_NEAR(pf.vm(i), recorded.vm[k], 1e-7) << recorded.bus[k];
    EXPECT_NEAR(pf.va_rad(i) * 180.0 / std::numbers::pi, recorded.va_deg[k], 1e-6)
        << recorded.bus[k];
  }
}

TEST(MatpowerImport, MachinesWithoutDynamicsAreRefusedByTheModels) {
  const Case c = WrittenAndRead(ImportMatpowerCase(Case9()));
  EXPECT_NO_THROW(SolvePowerFlow(c));
  EXPECT_THAT([&] { LinearizeCase(c, ModelOrder::kFourth, ExciterChoice::kPaper, kControlStepS); },
              ::testing::ThrowsMessage<InputError>(
                  AllOf(HasSubstr("imported.yaml"), HasSubstr("G1 (bus 1), G2 (bus 2), G3 (bus 3)"),
                        HasSubstr("no dynamic data"), HasSubstr("--dynamics PST_FILE.m"))));
}

TEST(MatpowerImport, DynamicsFromAPstFileByBus) {
  // Machines at buses 2 and 3 of case9 in a PST file of the same numbering; then also at 1.
  const std::string pst = test::TempForThisTest(
      "machines.m",
      "bus = [1 1.04 0 0 0 0 0 0 0 1; 2 1.025 0 1.63 0 0 0 0 0 2; 3 1.025 0 0.85 0 0 0 0 0 2;\n"
      "       4 1 0 0 0 0 0 0 0 3];\n"
      "mac_con = [\n"
      "2 2 200 0.02 0 0.2 0.03 0.025 8 0.03 0.19 0.05 0.025 0.4 0.05 6.5 0;\n"
      "3 3 100 0.02 0 0.2 0.03 0.025 8 0.03 0.19 0.05 0.025 0.4 0.05 6.5 0];\n");
  ImportedCase imported = ImportMatpowerCase(Case9());
  EXPECT_THAT([&] { AddPstDynamics(pst, &imported); },
              ::testing::ThrowsMessage<InputError>(
                  AllOf(HasSubstr(pst), HasSubstr("no machine at bus 1"), HasSubstr("G1"))));
  std::string pst_text = test::ReadFile(pst);
  pst_text.replace(pst_text.find("mac_con = [\n"), 12,
                   "mac_con = [\n1 1 100 0.02 0 0.2 0.03 0.025 8 0.03 0.19 0.05 0.025 0.4 0.05 "
                   "6.5 0;\n");
  const std::string all = test::TempForThisTest("all_machines.m", pst_text);
  imported = ImportMatpowerCase(Case9());
  AddPstDynamics(all, &imported);
  const Case c = WrittenAndRead(imported);
  ASSERT_EQ(c.generators.size(), 3u);
  EXPECT_EQ(c.generators[1].id, "G2");  // MATPOWER's generator, PST's machine
  EXPECT_DOUBLE_EQ(c.generators[1].xd, 0.2 * 100.0 / 200.0);
  EXPECT_DOUBLE_EQ(c.generators[1].h_s, 6.5 * 200.0 / 100.0);
  EXPECT_NO_THROW(LinearizeCase(c, ModelOrder::kFourth, ExciterChoice::kPaper, kControlStepS));
}

}  // namespace
}  // namespace wadc

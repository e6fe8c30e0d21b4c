// The CLI's refusals name its own options, with one stderr line and exit status 2: compare's duration (which must
// leave a power window after the settle time), its energy beyond the generator's reach, its frame limit; inspect's
// non-finite h; sweep-plate's one height between two ends; an output path that cannot be written, before anything is
// computed; a number list with an empty item, a hexadecimal or a padded number.
#include <gtest/gtest.h>

#include <algorithm>
#include <string>

#include "tests/server/support/shell_command.hpp"

namespace nnm::test {
namespace {

const std::string kModel = std::string(NNM_SOURCE_DIR) + "/meshes/david_arm/david_arm.json";

void expect_refusal_naming(const std::string& arguments, const std::string& option) {
  const CommandOutput r = run_nnm(arguments);
  EXPECT_EQ(r.exit_code, 2) << arguments << ": " << r.text;
  EXPECT_EQ(std::count(r.text.begin(), r.text.end(), '\n'), 1) << r.text;
  EXPECT_NE(r.text.find("error: " + option + ":"), std::string::npos) << arguments << ": " << r.text;
}

const std::string kCompare = "compare --model " + kModel + " --preset \"candidate 2\" --generator 1";

TEST(CliMessages, CompareRefusesADurationWithoutAPowerWindowNamingDuration) {
  expect_refusal_naming(kCompare + " --energy 0.5 --duration 3", "--duration");      // before the 5 s settle time
  expect_refusal_naming(kCompare + " --energy 0.5 --duration 5.001", "--duration");  // 1 ms of power
  expect_refusal_naming(kCompare + " --energy 0.5 --duration 1e5", "--duration");    // 1e8 frames at 1000 Hz
}

TEST(CliMessages, CompareRefusesAReferenceStepWithoutTheSeamedReference) {
  // The Fourier reference has no sample step: the option would change nothing, so it is refused, not ignored.
  expect_refusal_naming(kCompare + " --energy 0.5 --esp-reference-step 0.002", "--esp-reference-step");
  expect_refusal_naming(kCompare + " --energy 0.5 --esp-reference fourier --esp-reference-step 0.002", "--esp-reference-step");
}

TEST(CliMessages, CompareNamesEnergyForAnEnergyBeyondTheGeneratorsReach) {
  // Generator 1 of candidate 2 ends at a deflection bound near 9 J: found while computing the modes, not by a check.
  expect_refusal_naming(kCompare + " --energy 50 --duration 6", "--energy");
}

TEST(CliMessages, InspectRefusesVelocitiesWhoseHOverflowsNamingQd) {
  expect_refusal_naming("inspect --model " + kModel + " --qd 1e160,0,0,0", "--qd");
  EXPECT_EQ(run_nnm("inspect --model " + kModel + " --qd 1,0,0,0").exit_code, 0);
}

TEST(CliMessages, SweepPlateRefusesOneHeightBetweenTwoEnds) {
  const std::string sweep = "sweep-plate --model " + kModel + " --scenario " + NNM_SOURCE_DIR +
                            "/meshes/david_arm/scenarios/impacts.json --heights ";
  expect_refusal_naming(sweep + "-0.52:-0.44:1", "--heights");
}

TEST(CliMessages, SweepPlateHeightsAreThreeStrictNumbers) {
  const std::string sweep = "sweep-plate --model " + kModel + " --scenario " + NNM_SOURCE_DIR +
                            "/meshes/david_arm/scenarios/impacts.json --heights ";
  expect_refusal_naming(sweep + "\"-0.52: -0.44:3\"", "--heights");  // istringstream once skipped the space
  expect_refusal_naming(sweep + "-0.52:-0.44:0x3", "--heights");
  expect_refusal_naming(sweep + "-0.52:-0.44:2.5", "--heights");
  expect_refusal_naming(sweep + "-0.52:-0.44", "--heights");
  expect_refusal_naming(sweep + "-0.52:-0.44:3:4", "--heights");
  expect_refusal_naming(sweep + "-0.52::3", "--heights");
}

// A refusal of an output path comes from the option parser: no progress line (modes prints one per point), nothing run.
void expect_output_refused(const std::string& arguments, const std::string& option, const std::string& reason) {
  expect_refusal_naming(arguments, option);
  const CommandOutput r = run_nnm(arguments);
  EXPECT_NE(r.text.find(reason), std::string::npos) << r.text;
  EXPECT_EQ(r.text.find("points"), std::string::npos) << "computed before the refusal: " << r.text;
}

TEST(CliMessages, AnOutputPathThatCannotBeWrittenIsRefusedBeforeTheComputation) {
  const std::string modes = "modes --model " + kModel + " --preset \"candidate 1\" --generators 1";
  expect_output_refused(modes + " --out /nonexistent-nnm-dir/result.json", "--out", "does not exist");
  expect_output_refused(modes + " --out /tmp", "--out", "it is a directory");
  expect_output_refused(modes + " --csv /etc/passwd/csv", "--csv", "is not a directory");  // below a regular file
  const std::string simulate =
      "simulate --model " + kModel + " --scenario " + NNM_SOURCE_DIR + "/meshes/david_arm/scenarios/impacts.json";
  expect_output_refused(simulate + " --csv /nonexistent-nnm-dir/frames.csv", "--csv", "does not exist");
  expect_output_refused(kCompare + " --energy 0.5 --out /etc/passwd/out.json", "--out", "is not a directory");
}

TEST(CliMessages, NumberListsRefuseAnEmptyItemAHexadecimalAndPadding) {
  const std::string modes = "modes --model " + kModel + " --q-eq-deg ";
  expect_refusal_naming(modes + "10,20,30,40,", "--q-eq-deg");  // getline once dropped the trailing empty item
  expect_refusal_naming(modes + "10,,30,40", "--q-eq-deg");
  expect_refusal_naming(modes + "0x10,20,30,40", "--q-eq-deg");  // strtod reads 16
  expect_refusal_naming(modes + "\" 10,20,30,40\"", "--q-eq-deg");
  expect_refusal_naming("modes --model " + kModel + " --max-energy 0x1", "--max-energy");
  const CommandOutput accepted =
      run_nnm("modes --model " + kModel + " --preset \"candidate 1\" --generators 1 --max-energy +1e-2");
  EXPECT_EQ(accepted.exit_code, 0) << accepted.text;  // a leading + and an exponent are numbers
}

}  // namespace
}  // namespace nnm::test

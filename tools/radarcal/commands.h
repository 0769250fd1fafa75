// Entry points of the commands, one file each in tools/radarcal/.
#ifndef RADARCAL_TOOLS_COMMANDS_H_
#define RADARCAL_TOOLS_COMMANDS_H_

namespace radarcal::cli {

int RunApply();
int RunBench();
int RunCalibrate();
int RunCrlb();
int RunExpectedCrlb();  // crlb --route / --expected
int RunDemo();
int RunFriendStudy();
int RunImport();
int RunMerge();
int RunPlan();
int RunSimulate();
int RunStudy();

}  // namespace radarcal::cli

#endif  // RADARCAL_TOOLS_COMMANDS_H_

# CMake generated Testfile for 
# Source directory: /work/wt/telemetry
# Build directory: /work/wt/telemetry/build2
# 
# This file includes the relevant testing commands required for 
# testing this directory and lists subdirectories to be tested as well.
subdirs("tools/python")
subdirs("tests")

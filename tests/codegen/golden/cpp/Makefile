# created by fsc from striker.fsc once; this file is yours: fsc never overwrites it
# Builds the controller generated from striker.fsc with its driver and your actions.
CXX = g++
CXXFLAGS = -std=c++17 -O2 -Wall -Wextra -Werror
HEADERS = controller.hpp robot.hpp soccer_actions.hpp fsc/runtime.hpp

striker: driver.cpp actions.cpp $(HEADERS)
	$(CXX) $(CXXFLAGS) -I. -o $@ driver.cpp actions.cpp

.PHONY: clean
clean:
	rm -f striker

# created by fsc from striker.fsc once; this file is yours: fsc never overwrites it
# Builds the controller generated from striker.fsc with its driver and your actions.
CXX = g++
CXXFLAGS = -std=c++17 -O2 -Wall -Wextra -Werror
# the live link (--link PORT, SPEC section 9) in the driver; make FSC_LINK=0 leaves it out
FSC_LINK ?= 1
LINK_FLAGS = -DFSC_LINK=$(FSC_LINK) $(if $(filter 1,$(FSC_LINK)),-pthread)
HEADERS = controller.hpp robot.hpp soccer_actions.hpp fsc/runtime.hpp fsc/link.hpp

striker: driver.cpp actions.cpp $(HEADERS)
	$(CXX) $(CXXFLAGS) $(LINK_FLAGS) -I. -o $@ driver.cpp actions.cpp

.PHONY: clean
clean:
	rm -f striker

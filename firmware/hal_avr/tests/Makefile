# SPDX-License-Identifier: MIT
# Host tests of the portable parts of firmware/hal_avr (the TWI state machine and timeouts, bus
# recovery, the I2C chip drivers against simulated devices, the shield bit map, echo timing,
# the command line, the EEPROM settings). GoogleTest (Debian libgtest-dev), g++ with the core's
# strict warnings. tests/test_hal_avr.py builds and runs this.
#   make -C firmware/hal_avr/tests [BUILD=dir] && dir/test_hal_avr
ROOT := $(abspath $(dir $(lastword $(MAKEFILE_LIST)))/../../..)
BUILD ?= $(ROOT)/build/hal-host-tests
CXX ?= g++
CXXFLAGS ?= -O1 -g
WARN := -Wall -Wextra -Wconversion -Wdouble-promotion -Wshadow -Werror
INC := -I$(ROOT)/firmware -I$(ROOT)/firmware/core/src -I$(ROOT)/firmware/hal_avr/tests

# Portable HAL sources (no Arduino.h, no avr/*) and the core files they use.
HAL := twi_engine mpu6050 magnetometer lcd_pcf8574 shield_bits hal_settings boot_config
CORE := util/crc8 app/board_config log/fixed_text
SRC := $(HAL:%=$(ROOT)/firmware/hal_avr/%.cpp) $(CORE:%=$(ROOT)/firmware/core/src/rover/%.cpp) \
       $(sort $(wildcard $(ROOT)/firmware/hal_avr/tests/*.cpp))
OBJ := $(patsubst $(ROOT)/%.cpp,$(BUILD)/obj/%.o,$(SRC))
BIN := $(BUILD)/test_hal_avr

.PHONY: all run clean
all: $(BIN)
run: $(BIN)
	$(BIN)

$(BUILD)/obj/%.o: $(ROOT)/%.cpp
	@mkdir -p $(dir $@)
	$(CXX) -std=c++17 $(CXXFLAGS) $(WARN) $(INC) -MMD -MP -c $< -o $@

$(BIN): $(OBJ)
	$(CXX) -o $@ $^ -lgtest -lgtest_main -pthread

clean:
	rm -rf $(BUILD)

-include $(OBJ:.o=.d)

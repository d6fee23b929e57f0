# The simavr harness (host program, libsimavr) and its self-test firmware.
#   make -C firmware/avr/harness            build the harness
#   make -C firmware/avr/harness testfw     build the two self-test .elf files (avr-gcc)
#   make -C firmware/avr/harness selftest   run the harness on them and check its own emulation
# The harness links the host build of firmware/core (same glob as firmware/core/CMakeLists.txt:
# every .cpp under firmware/core/src/rover/) so that it decodes, encodes and cross-checks with the
# code the boards run. Output goes to $(OUT) (default build/avr-harness; build/avr/ belongs to the firmware build).
ROOT := $(abspath $(dir $(lastword $(MAKEFILE_LIST)))/../../..)
OUT ?= $(ROOT)/build/avr-harness
HERE := $(ROOT)/firmware/avr/harness
CORE := $(ROOT)/firmware/core/src

CXX ?= g++
HOST_CXXFLAGS ?= -O2 -g
CORE_SRC := $(shell find $(CORE)/rover -name '*.cpp' | sort)
CORE_OBJ := $(patsubst $(CORE)/%.cpp,$(OUT)/core/%.o,$(CORE_SRC))
HARNESS_SRC := $(sort $(wildcard $(HERE)/src/*.cpp))
HARNESS_OBJ := $(patsubst $(HERE)/src/%.cpp,$(OUT)/obj/%.o,$(HARNESS_SRC))
HARNESS := $(OUT)/megarover-avr-harness

.PHONY: all testfw selftest clean
.SECONDARY:
all: $(HARNESS)

$(OUT)/core/%.o: $(CORE)/%.cpp
	@mkdir -p $(dir $@)
	$(CXX) -std=gnu++14 $(HOST_CXXFLAGS) -fno-exceptions -fno-rtti -I$(CORE) -MMD -MP -c $< -o $@

$(OUT)/obj/%.o: $(HERE)/src/%.cpp
	@mkdir -p $(dir $@)
	$(CXX) -std=gnu++17 $(HOST_CXXFLAGS) -Wall -Wextra -I$(CORE) -I/usr/include/simavr -MMD -MP -c $< -o $@

$(HARNESS): $(HARNESS_OBJ) $(CORE_OBJ)
	$(CXX) -o $@ $^ -lsimavr -lm

# ---- self-test firmware (avr-gcc, Arduino core as an archive: TOOLCHAIN.md section 3c) ----------
A := /usr/share/arduino/hardware/arduino/avr
TFW := $(OUT)/testfw
AVR_CC := avr-gcc
AVR_CXX := avr-g++
MCU := -mmcu=atmega2560 -DF_CPU=16000000L -DARDUINO=10819 -DARDUINO_AVR_MEGA2560 -DARDUINO_ARCH_AVR
AINC := -I$(A)/cores/arduino -I$(A)/variants/mega -I$(A)/libraries/Wire/src -I$(A)/libraries/Wire/src/utility \
        -I$(A)/libraries/SPI/src
ACOMMON := -Os -g -Wall -ffunction-sections -fdata-sections $(MCU) $(AINC)
ACXXFLAGS := $(ACOMMON) -std=gnu++14 -fpermissive -fno-exceptions -fno-rtti -fno-threadsafe-statics -DDECIMAL_DIG=9
ACFLAGS := $(ACOMMON) -std=gnu11
ARDUINO_SRC := $(wildcard $(A)/cores/arduino/*.c $(A)/cores/arduino/*.cpp $(A)/cores/arduino/*.S) \
               $(A)/libraries/Wire/src/Wire.cpp $(A)/libraries/Wire/src/utility/twi.c $(A)/libraries/SPI/src/SPI.cpp
ARDUINO_OBJ := $(patsubst $(A)/%,$(TFW)/arduino/%.o,$(ARDUINO_SRC))
# The whole core as an archive (the linker keeps what the test firmware uses: the frame codec).
TFW_CORE_OBJ := $(patsubst $(CORE)/%.cpp,$(TFW)/core/%.o,$(CORE_SRC))

$(TFW)/arduino/%.c.o: $(A)/%.c
	@mkdir -p $(dir $@)
	$(AVR_CC) $(ACFLAGS) -c $< -o $@
$(TFW)/arduino/%.cpp.o: $(A)/%.cpp
	@mkdir -p $(dir $@)
	$(AVR_CXX) $(ACXXFLAGS) -c $< -o $@
$(TFW)/arduino/%.S.o: $(A)/%.S
	@mkdir -p $(dir $@)
	$(AVR_CC) -x assembler-with-cpp $(MCU) $(AINC) -c $< -o $@
$(TFW)/libarduino.a: $(ARDUINO_OBJ)
	rm -f $@ && avr-ar rcs $@ $^
$(TFW)/core/%.o: $(CORE)/%.cpp
	@mkdir -p $(dir $@)
	$(AVR_CXX) $(ACXXFLAGS) -I$(CORE) -MMD -MP -c $< -o $@
$(TFW)/%.o: $(HERE)/testfw/%.cpp
	@mkdir -p $(dir $@)
	$(AVR_CXX) $(ACXXFLAGS) -I$(CORE) -I$(HERE)/testfw -MMD -MP -c $< -o $@
$(TFW)/libcore.a: $(TFW_CORE_OBJ)
	rm -f $@ && avr-ar rcs $@ $^
$(TFW)/%.elf: $(TFW)/%.o $(TFW)/libcore.a $(TFW)/libarduino.a
	$(AVR_CC) -Os -mmcu=atmega2560 -Wl,--gc-sections -o $@ $^ -lm

testfw: $(TFW)/sensor_testfw.elf $(TFW)/motor_testfw.elf

selftest: $(HARNESS) testfw
	$(HARNESS) --board sensor --elf $(TFW)/sensor_testfw.elf --pins-header $(HERE)/testfw/testfw_pins.h \
	  --seconds 3 --selftest
	$(HARNESS) --board motor --elf $(TFW)/motor_testfw.elf --pins-header $(HERE)/testfw/testfw_pins.h \
	  --seconds 3 --selftest

clean:
	rm -rf $(OUT)

-include $(HARNESS_OBJ:.o=.d) $(CORE_OBJ:.o=.d) $(TFW_CORE_OBJ:.o=.d) $(TFW)/sensor_testfw.d $(TFW)/motor_testfw.d

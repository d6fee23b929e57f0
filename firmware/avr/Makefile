# SPDX-License-Identifier: MIT
# AVR build of the two sketches (ATmega2560, Arduino Mega 2560) with plain avr-gcc (TOOLCHAIN.md 3c).
#
#   make -C firmware/avr                  build/avr/{sensor_board,motor_board}.{elf,hex}
#   make -C firmware/avr upload BOARD=sensor PORT=/dev/ttyACM0     (or BOARD=motor)
#   make -C firmware/avr sizes            avr-size of both boards
#   make -C firmware/avr ram-report       largest RAM symbols of both boards (avr-nm --size-sort -S)
#   make -C firmware/avr clean
#
# One source list: the core is globbed exactly as firmware/core/CMakeLists.txt does for the host,
# i.e. every .cpp under firmware/core/src/rover/<area>/ (recursively) for each <area> of
# ROVER_CORE_AREAS, which is read from the top-level CMakeLists.txt rather than repeated here.
# The HAL is every .cpp in firmware/hal_avr/ and firmware/hal_avr/sd/ (not hal_avr/tests/, which is
# host-only). The Arduino core (Debian arduino-core-avr) is archived, so that only the parts the
# sketches use are linked (an unarchived core links all four Serial buffers: +500 B RAM).
# Extra defines for our code, e.g. a different default link: make EXTRA_DEFS=-DROVER_LINK_DEFAULT=1

ROOT := $(abspath $(dir $(lastword $(MAKEFILE_LIST)))/../..)
BUILD ?= $(ROOT)/build/avr
ARDUINO_AVR ?= /usr/share/arduino/hardware/arduino/avr
EXTRA_DEFS ?=

CC := avr-gcc
CXX := avr-g++
AR := avr-gcc-ar
OBJCOPY := avr-objcopy
SIZE := avr-size
NM := avr-nm
AVRDUDE ?= avrdude

MCU := atmega2560
F_CPU := 16000000L
ARCH := -mmcu=$(MCU)
DEFS := -DF_CPU=$(F_CPU) -DARDUINO=10819 -DARDUINO_AVR_MEGA2560 -DARDUINO_ARCH_AVR
# LTO=0 builds without link-time optimisation (bigger, but the map file then attributes every
# section to its object file: make LTO=0 BUILD=$(ROOT)/build/avr-nolto ram-report).
LTO ?= 1
ifeq ($(LTO),1)
LTO_FLAGS := -flto
LTO_LINK := -flto -fuse-linker-plugin
else
LTO_FLAGS :=
LTO_LINK :=
endif
OPT := -Os -g $(LTO_FLAGS) -ffunction-sections -fdata-sections
DEPS = -MMD -MP
ARD_INC := -I$(ARDUINO_AVR)/cores/arduino -I$(ARDUINO_AVR)/variants/mega -I$(ARDUINO_AVR)/libraries/SPI/src
PRJ_INC := -I$(ROOT)/firmware -I$(ROOT)/firmware/core/src
# gcc-avr 5.4's <float.h> lacks DECIMAL_DIG in C++, which core 1.8.7 WString.cpp needs (TOOLCHAIN.md 3).
CXX_COMMON := -std=gnu++14 -fno-exceptions -fno-threadsafe-statics -DDECIMAL_DIG=9
# The Arduino core is third-party code: built with its platform.txt flags, whose default warning
# level is -w (it warns under -Wall -Wextra, e.g. unused parameters in its USB stubs).
ARD_CFLAGS := $(ARCH) $(DEFS) $(OPT) -std=gnu11 -w $(ARD_INC)
ARD_CXXFLAGS := $(ARCH) $(DEFS) $(OPT) $(CXX_COMMON) -fpermissive -w $(ARD_INC)
ARD_ASFLAGS := $(ARCH) $(DEFS) -x assembler-with-cpp $(ARD_INC)
# Our code (core, HAL, sketches): the AVR-side warnings of BRIEF.md, no -fpermissive.
# -fno-tree-switch-conversion: GCC turns dense switches into lookup tables (the CSWTCH.* symbols),
# which on the AVR are copied into RAM; compare chains cost a little flash and no RAM (~90 B saved).
PRJ_CXXFLAGS := $(ARCH) $(DEFS) $(OPT) $(CXX_COMMON) -fno-rtti -fno-tree-switch-conversion -Wall -Wextra \
  $(EXTRA_DEFS) $(ARD_INC) $(PRJ_INC)
LDFLAGS := $(ARCH) -Os -g $(LTO_LINK) -Wl,--gc-sections -Wall -Wextra

# ---- sources --------------------------------------------------------------------------------------
# (Make counts parentheses inside $(shell ...), hence LP/RP for the literal ones of the pattern.)
LP := (
RP := )
AREAS := $(shell sed -n 's/^[[:space:]]*set$(LP)ROVER_CORE_AREAS[[:space:]][[:space:]]*\$(LP)[^$(RP)]*\$(RP)$(RP).*/\1/p' $(ROOT)/CMakeLists.txt)
ifeq ($(strip $(AREAS)),)
$(error could not read ROVER_CORE_AREAS from $(ROOT)/CMakeLists.txt)
endif
CORE_SRC := $(foreach a,$(AREAS),$(sort $(shell find $(ROOT)/firmware/core/src/rover/$(a) -name '*.cpp' 2>/dev/null)))
HAL_SRC := $(sort $(wildcard $(ROOT)/firmware/hal_avr/*.cpp $(ROOT)/firmware/hal_avr/sd/*.cpp))
ARD_C := $(sort $(wildcard $(ARDUINO_AVR)/cores/arduino/*.c))
ARD_CPP := $(sort $(wildcard $(ARDUINO_AVR)/cores/arduino/*.cpp)) $(ARDUINO_AVR)/libraries/SPI/src/SPI.cpp
ARD_S := $(sort $(wildcard $(ARDUINO_AVR)/cores/arduino/*.S))
BOARDS := sensor_board motor_board

obj = $(patsubst $(ROOT)/%,$(BUILD)/obj/%.o,$(1))
ardobj = $(patsubst $(ARDUINO_AVR)/%,$(BUILD)/obj/arduino/%.o,$(1))
CORE_OBJ := $(call obj,$(CORE_SRC))
HAL_OBJ := $(call obj,$(HAL_SRC))
ARD_OBJ := $(call ardobj,$(ARD_C) $(ARD_CPP) $(ARD_S))

ELF := $(foreach b,$(BOARDS),$(BUILD)/$(b).elf)
HEX := $(ELF:.elf=.hex)

.PHONY: all sizes ram-report upload clean print-sources print-flags
all: $(ELF) $(HEX)

# ---- compile --------------------------------------------------------------------------------------
# Every object depends on a stamp of the flags, rewritten only when they change (EXTRA_DEFS, LTO).
STAMP := $(BUILD)/flags.stamp
FLAGS_NOW := $(ARD_CFLAGS) | $(ARD_CXXFLAGS) | $(PRJ_CXXFLAGS) | $(LDFLAGS)
$(shell mkdir -p $(BUILD))
ifneq ($(file <$(STAMP)),$(FLAGS_NOW))
$(file >$(STAMP),$(FLAGS_NOW))
endif

$(BUILD)/obj/arduino/%.c.o: $(ARDUINO_AVR)/%.c $(STAMP)
	@mkdir -p $(dir $@)
	$(CC) $(ARD_CFLAGS) $(DEPS) -c $< -o $@
$(BUILD)/obj/arduino/%.cpp.o: $(ARDUINO_AVR)/%.cpp $(STAMP)
	@mkdir -p $(dir $@)
	$(CXX) $(ARD_CXXFLAGS) $(DEPS) -c $< -o $@
$(BUILD)/obj/arduino/%.S.o: $(ARDUINO_AVR)/%.S $(STAMP)
	@mkdir -p $(dir $@)
	$(CC) $(ARD_ASFLAGS) $(DEPS) -c $< -o $@
$(BUILD)/obj/%.cpp.o: $(ROOT)/%.cpp $(STAMP)
	@mkdir -p $(dir $@)
	$(CXX) $(PRJ_CXXFLAGS) $(DEPS) -c $< -o $@
# A sketch is plain C++ (it includes Arduino.h and declares before use), so no .ino preprocessing.
$(BUILD)/obj/%.ino.o: $(ROOT)/%.ino $(STAMP)
	@mkdir -p $(dir $@)
	$(CXX) $(PRJ_CXXFLAGS) $(DEPS) -x c++ -c $< -o $@

# ---- archives and link ----------------------------------------------------------------------------
$(BUILD)/libarduino.a: $(ARD_OBJ)
	@rm -f $@
	$(AR) rcs $@ $^
$(BUILD)/librover.a: $(CORE_OBJ)
	@rm -f $@
	$(AR) rcs $@ $^
$(BUILD)/libhal.a: $(HAL_OBJ)
	@rm -f $@
	$(AR) rcs $@ $^

LIBS := $(BUILD)/libhal.a $(BUILD)/librover.a $(BUILD)/libarduino.a
define link_board
$(BUILD)/$(1).elf: $(BUILD)/obj/firmware/sketches/$(1)/$(1).ino.o $(LIBS) $(STAMP)
	$$(CC) $$(LDFLAGS) -Wl,-Map,$(BUILD)/$(1).map -o $$@ $$< $$(LIBS) -lm
endef
$(foreach b,$(BOARDS),$(eval $(call link_board,$(b))))
$(BUILD)/%.hex: $(BUILD)/%.elf
	$(OBJCOPY) -O ihex -R .eeprom $< $@

# ---- tools ----------------------------------------------------------------------------------------
sizes: $(ELF)
	@for e in $(ELF); do $(SIZE) -C --mcu=$(MCU) $$e; done

ram-report: $(ELF)
	@for e in $(ELF); do echo "== $$(basename $$e .elf): 15 largest RAM symbols (data/bss)"; \
	  $(NM) --size-sort -S -C $$e | awk 'tolower($$3) ~ /^[bdv]$$/' | tail -15; done

# Flash one board: make upload BOARD=sensor|motor PORT=/dev/ttyACM0 (stk500v2 bootloader, 115200).
BOARD ?=
PORT ?= /dev/ttyACM0
upload: all
	@case "$(BOARD)" in sensor|motor) ;; *) echo "usage: make upload BOARD=sensor|motor PORT=/dev/ttyACM0" >&2; exit 2;; esac
	$(AVRDUDE) -p $(MCU) -c wiring -P $(PORT) -b 115200 -D -U flash:w:$(BUILD)/$(BOARD)_board.hex:i

print-sources:
	@echo "areas: $(AREAS)"; echo "core: $(words $(CORE_SRC)) files"; echo "hal: $(notdir $(HAL_SRC))"

# The compile and link flags of our code, for programs built against librover.a (bench/bench_avr.py).
print-flags:
	@echo "CXXFLAGS $(PRJ_CXXFLAGS)"; echo "LDFLAGS $(LDFLAGS)"

clean:
	rm -rf $(BUILD)

-include $(shell find $(BUILD)/obj -name '*.d' 2>/dev/null)

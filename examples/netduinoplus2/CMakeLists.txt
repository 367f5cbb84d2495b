# An out-of-tree firmware for the Netduino Plus 2 (STM32F405) that uses the
# installed irkgen package: the crane integrator in single precision, called
# as an NMPC loop would, with its cycle count read from the DWT counter on
# silicon (SysTick under QEMU).
#   cmake -S examples/netduinoplus2 -B build-example \
#     -DCMAKE_TOOLCHAIN_FILE=<prefix>/share/irkgen/toolchains/arm-none-eabi.cmake \
#     -DCMAKE_PREFIX_PATH=<prefix>
cmake_minimum_required(VERSION 3.20)
project(crane_firmware C)
find_package(irkgen REQUIRED)

add_executable(crane_firmware.elf main.c)
target_compile_options(crane_firmware.elf PRIVATE -O2 -std=c89 -pedantic -Wall -Wextra -Werror)
irkgen_add_board_support(crane_firmware.elf BOARD netduinoplus2)
irkgen_add_integrator(crane_firmware.elf MODEL ${CMAKE_CURRENT_SOURCE_DIR}/crane.irk METHOD gl4 STEPS 4
                      HORIZON 0.1 PRECISION single PREFIX crane_)

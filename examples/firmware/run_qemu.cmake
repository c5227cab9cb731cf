# Runs the Cortex-M7 example under QEMU (mps2-an500, semihosting) and checks that it exits 0
# and prints "verdict: PASS". Usage: cmake -DQEMU=qemu-system-arm -DELF=x.elf -P run_qemu.cmake
execute_process(COMMAND ${QEMU} -M mps2-an500 -nographic -monitor none -serial none -semihosting -kernel ${ELF}
                TIMEOUT 150 RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
message("${out}${err}")
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "qemu-system-arm exited with '${rc}' (0 expected: the program's semihosting exit on PASS)")
endif()
if(NOT "${out}${err}" MATCHES "\nverdict: PASS ")
  message(FATAL_ERROR "no 'verdict: PASS' line")
endif()

// SPDX-License-Identifier: MIT
// Start-up code for the Cortex-M7 of mps2-an500: the vector table, the reset handler (FPU on,
// .data copied, .bss zeroed, static constructors, firmware_main) and a fault handler that reports and
// stops. No C library start-up files and no heap: the linker script defines no heap region.
#include <cstdint>

#include "semihosting.hpp"

extern "C" {
// From the linker script (mps2_an500.ld).
extern std::uint32_t __data_load__[], __data_start__[], __data_end__[], __bss_start__[], __bss_end__[];
extern std::uint32_t __stack_bottom__[], __stack_top__[];
extern void (*__init_array_start[])();
extern void (*__init_array_end[])();

int firmware_main();  // main.cpp (C++ forbids calling main itself)
[[noreturn]] void Reset_Handler() noexcept;
[[noreturn]] void Fault_Handler() noexcept;
}

namespace {
using Handler = void (*)();
// CPACR, the Coprocessor Access Control Register: CP10 and CP11 (the FPU) are off at reset.
constexpr std::uintptr_t kCpacr = 0xE000ED88u;
constexpr std::uint32_t kCp10Cp11FullAccess = 0xFu << 20;
constexpr std::uint32_t kStackPaint = 0xA5A5A5A5u;
}  // namespace

namespace firmware {
unsigned long stack_used() noexcept {
  const std::uint32_t* p = __stack_bottom__;
  while (p < __stack_top__ && *p == kStackPaint) ++p;
  return static_cast<unsigned long>(reinterpret_cast<std::uintptr_t>(__stack_top__) - reinterpret_cast<std::uintptr_t>(p));
}
}  // namespace firmware

// The vector table at address 0 (VTOR's reset value): the initial stack pointer, then the
// handlers. Every exception but reset is a fault here: the program uses no interrupts.
__attribute__((section(".isr_vector"), used)) const Handler kVectorTable[16] = {
    reinterpret_cast<Handler>(__stack_top__),  // initial main stack pointer
    Reset_Handler,
    Fault_Handler,  // NMI
    Fault_Handler,  // HardFault
    Fault_Handler,  // MemManage
    Fault_Handler,  // BusFault
    Fault_Handler,  // UsageFault (e.g. a float instruction with the FPU still off)
    nullptr, nullptr, nullptr, nullptr,
    Fault_Handler,  // SVCall
    Fault_Handler,  // DebugMonitor
    nullptr,
    Fault_Handler,  // PendSV
    Fault_Handler,  // SysTick
};

extern "C" void Reset_Handler() noexcept {
  // The FPU first: any floating-point instruction before this faults. The barriers make the
  // new access rights visible before the next instruction (Arm's recommended sequence).
  *reinterpret_cast<volatile std::uint32_t*>(kCpacr) |= kCp10Cp11FullAccess;
  __asm__ volatile("dsb\n\tisb" ::: "memory");
  // .data: initial values from flash to RAM (QEMU's -kernel put them at their load address).
  const std::uint32_t* from = __data_load__;
  for (std::uint32_t* to = __data_start__; to < __data_end__;) *to++ = *from++;
  for (std::uint32_t* to = __bss_start__; to < __bss_end__;) *to++ = 0;
  // Paint the stack below the current frame, to measure its high-water mark (stack_used()).
  std::uint32_t* sp = nullptr;
  __asm__ volatile("mov %0, sp" : "=r"(sp));
  for (std::uint32_t* p = __stack_bottom__; p < sp - 64;) *p++ = kStackPaint;
  for (void (**ctor)() = __init_array_start; ctor < __init_array_end; ++ctor) (*ctor)();
  firmware::exit(firmware_main() == 0);
}

extern "C" void Fault_Handler() noexcept {
  firmware::Line line;
  line << "verdict: FAIL (fault exception)";
  line.flush();
  firmware::exit(false);
}

// Fault handlers: print which exception hit and where, then exit with 128 + the exception number
// (HardFault 131, MemManage 132, BusFault 133, UsageFault 134), so that a crash on QEMU fails the
// test run at once instead of hanging until the timeout.
#include <stdint.h>

#include "board.h"

#define SCB_CFSR (*(volatile uint32_t*)0xE000ED28u)
#define SCB_HFSR (*(volatile uint32_t*)0xE000ED2Cu)
#define SCB_MMFAR (*(volatile uint32_t*)0xE000ED34u)
#define SCB_BFAR (*(volatile uint32_t*)0xE000ED38u)

// What the core pushed on exception entry.
typedef struct {
    uint32_t r0, r1, r2, r3, r12, lr, pc, xpsr;
} ExceptionFrame;

static const char* exception_name(uint32_t number) {
    switch (number) {
        case 2: return "NMI";
        case 3: return "HardFault";
        case 4: return "MemManage";
        case 5: return "BusFault";
        case 6: return "UsageFault";
        case 11: return "SVCall";
        case 12: return "DebugMonitor";
        case 14: return "PendSV";
        case 15: return "SysTick";
        default: return "unexpected interrupt";
    }
}

static char* append(char* out, const char* text) {
    while (*text != '\0') *out++ = *text++;
    return out;
}

static char* append_hex(char* out, const char* label, uint32_t value) {
    out = append(out, label);
    out = append(out, "0x");
    for (int shift = 28; shift >= 0; shift -= 4) *out++ = "0123456789abcdef"[(value >> shift) & 0xFu];
    return out;
}

static char* append_dec(char* out, uint32_t value) {
    char digits[10];
    int n = 0;
    do {
        digits[n++] = (char)('0' + value % 10u);
        value /= 10u;
    } while (value != 0u);
    while (n > 0) *out++ = digits[--n];
    return out;
}

__attribute__((noreturn, used)) void slv_fault_report(const ExceptionFrame* frame) {
    uint32_t ipsr;
    __asm volatile("mrs %0, ipsr" : "=r"(ipsr));
    const uint32_t number = ipsr & 0x1FFu;

    char line[192];
    char* out = append(line, "\n*** FAULT: ");
    out = append(out, exception_name(number));
    out = append(out, " (exception ");
    out = append_dec(out, number);
    out = append(out, ")");
    out = append_hex(out, " pc=", frame->pc);
    out = append_hex(out, " lr=", frame->lr);
    out = append_hex(out, " cfsr=", SCB_CFSR);
    out = append_hex(out, " hfsr=", SCB_HFSR);
    out = append_hex(out, " mmfar=", SCB_MMFAR);
    out = append_hex(out, " bfar=", SCB_BFAR);
    out = append(out, "\n");
    *out = '\0';
    slv_board_puts(line);
    slv_board_exit(128 + (int)(number < 127u ? number : 127u));
}

// Picks the stack the frame was pushed on (EXC_RETURN bit 2) and hands it to the report.
__attribute__((naked)) void slv_fault_entry(void) {
    __asm volatile(
        "tst lr, #4\n"
        "ite eq\n"
        "mrseq r0, msp\n"
        "mrsne r0, psp\n"
        "b slv_fault_report\n");
}

// Handlers a device driver may provide (the firmware image's watchdog and time base); weak
// aliases of the fault entry, so that a program without that driver reports the exception.
void slv_board_nmi_handler(void) __attribute__((weak, alias("slv_fault_entry")));
void slv_board_timer0_handler(void) __attribute__((weak, alias("slv_fault_entry")));

// Deliberate violation for the CheckNoFloat self-test: FPU instructions and a soft-float call.
// Never linked into anything.
#include <stdint.h>

float scale_by_pi(int32_t value) { return (float)value * 3.14159265f; }

// int64 -> double has no FPU instruction: GCC calls __aeabi_l2d.
double widen(int64_t value) { return (double)value; }

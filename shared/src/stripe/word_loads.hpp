#pragma once
// Sixteen pixels in four 32-bit words, for the loops that read every pixel of a row range (row
// sums, the run search's skip). On the Cortex-M7 one LDM loads all four (one instruction instead
// of four LDRs: the instruction budget of docs/performance.md counts instructions); LDM needs a
// word-aligned address, which callers check. Elsewhere four memcpy loads, the same values.
#include <cstdint>
#include <cstring>

namespace slv::stripe::detail {

struct Words4 {
    std::uint32_t a;
    std::uint32_t b;
    std::uint32_t c;
    std::uint32_t d;
};

// Loads the 16 bytes at p and advances p past them. p must be 4-byte aligned on the M7 (an
// unaligned LDM faults); any address elsewhere. The LDM's registers are fixed: use a load's words
// before the next load, or the compiler spills them.
inline Words4 load_words4(const std::uint8_t*& p) {
#if defined(__ARM_ARCH_7EM__) && defined(__thumb2__)
    // LDM's register list must be ascending: fixed registers (r7 is the Thumb frame pointer).
    register std::uint32_t a asm("r4");
    register std::uint32_t b asm("r5");
    register std::uint32_t c asm("r6");
    register std::uint32_t d asm("r8");
    asm volatile("ldm %4!, {r4, r5, r6, r8}" : "=&r"(a), "=&r"(b), "=&r"(c), "=&r"(d), "+r"(p) : : "memory");
    return Words4{a, b, c, d};
#else
    Words4 w{};
    std::memcpy(&w.a, p, 4);
    std::memcpy(&w.b, p + 4, 4);
    std::memcpy(&w.c, p + 8, 4);
    std::memcpy(&w.d, p + 12, 4);
    p += 16;
    return w;
#endif
}

struct Words8 {
    Words4 low;
    Words4 high;
};

// As load_words4, 32 bytes in one LDM of eight registers.
inline Words8 load_words8(const std::uint8_t*& p) {
#if defined(__ARM_ARCH_7EM__) && defined(__thumb2__)
    register std::uint32_t a asm("r4");
    register std::uint32_t b asm("r5");
    register std::uint32_t c asm("r6");
    register std::uint32_t d asm("r8");
    register std::uint32_t e asm("r9");
    register std::uint32_t f asm("r10");
    register std::uint32_t g asm("r11");
    register std::uint32_t h asm("r12");
    asm volatile("ldm %8!, {r4, r5, r6, r8, r9, r10, r11, r12}"
                 : "=&r"(a), "=&r"(b), "=&r"(c), "=&r"(d), "=&r"(e), "=&r"(f), "=&r"(g), "=&r"(h), "+r"(p)
                 :
                 : "memory");
    return Words8{{a, b, c, d}, {e, f, g, h}};
#else
    const Words4 low = load_words4(p);
    return Words8{low, load_words4(p)};
#endif
}

[[nodiscard]] inline bool word_aligned(const std::uint8_t* p) { return (reinterpret_cast<std::uintptr_t>(p) & 3U) == 0; }

}  // namespace slv::stripe::detail

// Byte order of C3D numbers (C3D User Guide, "Processor type"): the parameter section header
// names the processor that wrote the file, 84 Intel (little-endian IEEE), 85 DEC (little-endian
// 16-bit words, VAX F_floating reals) or 86 MIPS/SGI (big-endian IEEE). Every multi-byte value of
// the file, header included, follows it. Shared by the reader and the writer.
#pragma once

#include <bit>
#include <cmath>
#include <cstdint>
#include <cstring>

namespace mimic::c3d {

enum class Processor : std::uint8_t { intel = 84, dec = 85, mips = 86 };

inline const char* processor_name(Processor p) {
    switch (p) {
        case Processor::intel: return "intel";
        case Processor::dec: return "dec";
        case Processor::mips: return "mips";
    }
    return "?";
}

inline std::uint16_t read_u16(const std::uint8_t* p, Processor proc) {
    return proc == Processor::mips ? std::uint16_t((p[0] << 8) | p[1]) : std::uint16_t(p[0] | (p[1] << 8));
}

inline std::int16_t read_i16(const std::uint8_t* p, Processor proc) {
    return std::bit_cast<std::int16_t>(read_u16(p, proc));
}

// A 4-byte real as double. DEC F_floating is 0.1m x 2^(e-128) stored as two little-endian words,
// the first holding sign, exponent and the high mantissa: swapping the words gives the IEEE bit
// pattern of 1.m x 2^(e-127), four times the value (the usual "swap halves, divide by 4"). Done in
// double so that exponents 1, 2 and 255, which IEEE single would turn into denormals or infinity,
// stay exact; exponent 0 is DEC's zero (or its reserved operand, read as 0).
inline double read_real(const std::uint8_t* p, Processor proc) {
    std::uint32_t bits = 0;
    switch (proc) {
        case Processor::intel:
            bits = std::uint32_t(p[0]) | std::uint32_t(p[1]) << 8 | std::uint32_t(p[2]) << 16 | std::uint32_t(p[3]) << 24;
            return double(std::bit_cast<float>(bits));
        case Processor::mips:
            bits = std::uint32_t(p[3]) | std::uint32_t(p[2]) << 8 | std::uint32_t(p[1]) << 16 | std::uint32_t(p[0]) << 24;
            return double(std::bit_cast<float>(bits));
        case Processor::dec: {
            bits = std::uint32_t(p[2]) | std::uint32_t(p[3]) << 8 | std::uint32_t(p[0]) << 16 | std::uint32_t(p[1]) << 24;
            const int exponent = int((bits >> 23) & 0xffu);
            if (exponent == 0) return 0.0;
            const double mantissa = 1.0 + double(bits & 0x7fffffu) / 8388608.0;  // 1.m
            const double value = std::ldexp(mantissa, exponent - 129);
            return (bits >> 31) ? -value : value;
        }
    }
    return 0.0;
}

inline void write_u16(std::uint8_t* p, std::uint16_t v, Processor proc) {
    if (proc == Processor::mips) {
        p[0] = std::uint8_t(v >> 8), p[1] = std::uint8_t(v);
    } else {
        p[0] = std::uint8_t(v), p[1] = std::uint8_t(v >> 8);
    }
}

inline void write_i16(std::uint8_t* p, std::int16_t v, Processor proc) { write_u16(p, std::bit_cast<std::uint16_t>(v), proc); }

// Writes a finite float. For DEC returns false when the value is outside F_floating's range
// (|x| >= 2^127); values below 2^-128 become 0. The inverse of read_real: exact for every float
// DEC can hold.
inline bool write_real(std::uint8_t* p, float value, Processor proc) {
    std::uint32_t bits = std::bit_cast<std::uint32_t>(value);
    if (proc == Processor::dec) {
        if (value == 0.0f) {
            bits = 0;
        } else {
            int exp2 = 0;
            const double fraction = std::frexp(double(std::fabs(value)), &exp2);  // 0.1m in [0.5, 1)
            int exponent = exp2 + 128;
            auto mantissa = std::uint32_t(std::ldexp(fraction, 24));  // exact: a float has 24 bits
            if (exponent > 255) return false;
            if (exponent < 1) {
                bits = 0;
            } else {
                bits = (value < 0 ? 0x80000000u : 0u) | std::uint32_t(exponent) << 23 | (mantissa & 0x7fffffu);
            }
        }
        p[0] = std::uint8_t(bits >> 16), p[1] = std::uint8_t(bits >> 24);
        p[2] = std::uint8_t(bits), p[3] = std::uint8_t(bits >> 8);
        return true;
    }
    if (proc == Processor::mips) {
        p[0] = std::uint8_t(bits >> 24), p[1] = std::uint8_t(bits >> 16), p[2] = std::uint8_t(bits >> 8), p[3] = std::uint8_t(bits);
    } else {
        p[0] = std::uint8_t(bits), p[1] = std::uint8_t(bits >> 8), p[2] = std::uint8_t(bits >> 16), p[3] = std::uint8_t(bits >> 24);
    }
    return true;
}

}  // namespace mimic::c3d

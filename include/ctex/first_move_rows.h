// SPDX-License-Identifier: MIT
// The layout of a format-3 first-move row (docs/FORMAT.md, "Path tables"), in one place for the
// runtime's lookups and open checks and the baker's writer and reader. Internal: not part of the
// stable API, and it may change with the format version.
//
// A row lists, for every target in target_rank order, the out-edge its first move takes, as runs
// (a run covers the positions from its own up to the next run's). The runs' start positions are
// stored Elias-Fano style (Elias 1974; Fano 1971): each position p is split into its low
// `low_bits` bits and its bucket p >> low_bits; the lows sit in fixed-width fields beside the
// run's edge, the buckets in unary in an "upper" bit string that has, for run i, a one at bit
// bucket(i) + i, and a zero for each bucket. A row of R runs over N targets then takes about
// R (low_bits + 2 + edge_bits) bits instead of R (bits(N) + edge_bits) for plain (position, edge)
// pairs.
//
//   bytes 0-1  R, the run count (little-endian, 1..N)
//   byte  2    low_bits (0..kMaxLowBits), chosen per row by the baker to make the row smallest
//   upper      RowUpperBits(R, N, low_bits) bits, bit i is bit (i % 8) of byte (i / 8)
//   fields     R fields of low_bits + edge_bits bits, field i at bit i (low_bits + edge_bits):
//              low part of run i's position, then its edge (all ones: no move)
//
// Upper and fields each start on a byte. The array of all rows ends with kRowPaddingBytes bytes
// after the last row so that the 8-byte loads below never leave it.
#pragma once

#include <bit>
#include <cstddef>
#include <cstdint>
#include <cstring>

namespace ctex::detail {

inline constexpr std::size_t kRowHeaderBytes = 3;
inline constexpr std::size_t kRowPaddingBytes = 8;
inline constexpr std::uint32_t kMaxLowBits = 15;

/// Eight bytes at `p` as a little-endian integer (any alignment).
inline std::uint64_t LoadLittle64(const std::uint8_t* p) {
  std::uint64_t value;
  std::memcpy(&value, p, sizeof value);
  if constexpr (std::endian::native == std::endian::big) value = __builtin_bswap64(value);
  return value;
}

/// `width` (at most 32) bits starting `bit` bits after `base`, bit 0 being bit 0 of base[0].
/// Reads the 8 bytes from base + bit / 8.
inline std::uint32_t LoadBits(const std::uint8_t* base, std::uint64_t bit, std::uint32_t width) {
  const std::uint64_t word = LoadLittle64(base + (bit >> 3)) >> (bit & 7);
  return std::uint32_t(word & ((std::uint64_t(1) << width) - 1));
}

/// Bits of a row's upper part: one 1 per run and one 0 per bucket of 2^low_bits targets.
constexpr std::uint64_t RowUpperBits(std::uint32_t runs, std::uint32_t targets,
                                     std::uint32_t low_bits) {
  return std::uint64_t(runs) + ((targets - 1) >> low_bits) + 1;
}

/// Bytes of a whole row (header, upper, fields) of `runs` runs over `targets` >= 1 targets.
constexpr std::size_t RowBytes(std::uint32_t runs, std::uint32_t targets, std::uint32_t low_bits,
                               std::uint32_t edge_bits) {
  return kRowHeaderBytes + std::size_t((RowUpperBits(runs, targets, low_bits) + 7) / 8) +
         std::size_t((std::uint64_t(runs) * (low_bits + edge_bits) + 7) / 8);
}

/// A row's run count and low_bits, from its header.
struct RowHeader {
  std::uint32_t runs = 0;
  std::uint32_t low_bits = 0;
};
inline RowHeader ReadRowHeader(const std::uint8_t* row) {
  return {std::uint32_t(row[0]) | std::uint32_t(row[1]) << 8, row[2]};
}

/// The bit position of the set bit of rank `k` (0 = lowest) in `word`, which has more than k.
inline std::uint32_t SelectBit(std::uint64_t word, std::uint32_t k) {
  std::uint32_t base = 0;
  // Halve the word three times by counting, then step through the last byte.
  for (std::uint32_t width = 32; width >= 8; width /= 2) {
    const std::uint32_t low =
        std::uint32_t(std::popcount(word & ((std::uint64_t(1) << width) - 1)));
    if (k >= low) {
      k -= low;
      word >>= width;
      base += width;
    }
  }
  for (; k > 0; --k) word &= word - 1;
  return base + std::uint32_t(std::countr_zero(word));
}

/// The edge field of the run covering `position` (< targets) in a row that passed DecodeRow, for
/// a table over `targets` targets with `edge_bits` edge bits. O(bucket / 64 + runs in the bucket).
inline std::uint32_t RowEdge(const std::uint8_t* row, std::uint32_t targets,
                             std::uint32_t edge_bits, std::uint32_t position) {
  const RowHeader header = ReadRowHeader(row);
  const std::uint8_t* upper = row + kRowHeaderBytes;
  const std::uint64_t upper_bits = RowUpperBits(header.runs, targets, header.low_bits);
  const std::uint8_t* fields = upper + (upper_bits + 7) / 8;
  const std::uint32_t field_bits = header.low_bits + edge_bits;
  const std::uint32_t bucket = position >> header.low_bits;
  // `bit` becomes the upper bit just after the bucket-th zero: the first run of the bucket, if
  // it has any; the runs before it are the runs of the earlier buckets.
  std::uint64_t bit = 0;
  if (bucket != 0) {
    std::uint32_t left = bucket;
    for (std::uint64_t word_bit = 0;; word_bit += 64) {
      if (word_bit >= upper_bits) return (1u << edge_bits) - 1u;  // not a checked row
      const std::uint64_t zeros = ~LoadLittle64(upper + word_bit / 8);
      const std::uint32_t count = std::uint32_t(std::popcount(zeros));
      if (count >= left) {
        bit = word_bit + SelectBit(zeros, left - 1) + 1;
        break;
      }
      left -= count;
    }
  }
  // The covering run is the last one of this bucket whose low part is <= the position's, or
  // else the last run of the earlier buckets (there is one: run 0 starts at position 0).
  const std::uint32_t low = position & ((1u << header.low_bits) - 1u);
  std::uint32_t run = std::uint32_t(bit - bucket);
  std::uint32_t found = run - 1u;
  for (; bit < upper_bits && (upper[bit >> 3] >> (bit & 7) & 1u) != 0; ++bit, ++run) {
    if (LoadBits(fields, std::uint64_t(run) * field_bits, header.low_bits) > low) break;
    found = run;
  }
  if (found >= header.runs) return (1u << edge_bits) - 1u;  // not a checked row
  return LoadBits(fields, std::uint64_t(found) * field_bits + header.low_bits, edge_bits);
}

/// Checks the row of `size` bytes at `row` (over `targets` targets, edges of `edge_bits` in
/// [1, 16]; 8 readable bytes must follow the row) and calls visit(position, edge) for each run in
/// order. The row must have a header, 1..targets runs, low_bits <= kMaxLowBits, exactly the size
/// RowBytes gives, exactly R ones in its upper bits, and positions strictly ascending from 0 and
/// below `targets`. Returns null when it does and every visit returned null; otherwise the first
/// problem found (a static string naming paths.rows) or what visit returned. Visits may already
/// have been made when a problem is returned (the bound on the last position is checked last).
template <typename Visit>
const char* DecodeRow(const std::uint8_t* row, std::size_t size, std::uint32_t targets,
                      std::uint32_t edge_bits, Visit&& visit) {
  if (size < kRowHeaderBytes) return "paths.rows: a row is shorter than its header";
  const RowHeader header = ReadRowHeader(row);
  if (header.runs == 0 || header.runs > targets)
    return "paths.rows: a row's run count is 0 or above N";
  if (header.low_bits > kMaxLowBits) return "paths.rows: a row's low_bits is above 15";
  if (size != RowBytes(header.runs, targets, header.low_bits, edge_bits)) {
    return "paths.rows: a row's size does not match its run count";
  }
  const std::uint8_t* upper = row + kRowHeaderBytes;
  const std::uint64_t upper_bits = RowUpperBits(header.runs, targets, header.low_bits);
  const std::uint8_t* fields = upper + (upper_bits + 7) / 8;
  const std::uint32_t field_bits = header.low_bits + edge_bits;
  const std::uint32_t low_mask = (1u << header.low_bits) - 1u;
  // Positions must ascend strictly from 0: the first run is bucket 0's first with a low part of 0
  // (checked here), every later one is above its predecessor, and only the last can reach N.
  if ((upper[0] & 1u) == 0 || (LoadBits(fields, 0, field_bits) & low_mask) != 0) {
    return "paths.rows: a row does not ascend from position 0";
  }
  std::uint32_t run = 0;
  std::int64_t previous = -1;
  std::uint64_t field_at = 0;
  for (std::uint64_t word_bit = 0; word_bit < upper_bits; word_bit += 64) {
    std::uint64_t ones = LoadLittle64(upper + word_bit / 8);
    if (upper_bits - word_bit < 64) ones &= (std::uint64_t(1) << (upper_bits - word_bit)) - 1;
    // Counted per word so that no field past the row's R is read.
    if (std::uint32_t(std::popcount(ones)) > header.runs - run) {
      return "paths.rows: a row's upper bits have more ones than runs";
    }
    for (; ones != 0; ones &= ones - 1, field_at += field_bits, ++run) {
      const std::uint64_t bucket = word_bit + std::uint64_t(std::countr_zero(ones)) - run;
      const std::uint32_t field = LoadBits(fields, field_at, field_bits);
      const std::int64_t position = std::int64_t(bucket << header.low_bits | (field & low_mask));
      if (position <= previous) return "paths.rows: a row does not ascend from position 0";
      if (const char* problem = visit(std::uint32_t(position), field >> header.low_bits)) {
        return problem;
      }
      previous = position;
    }
  }
  if (previous >= std::int64_t(targets)) return "paths.rows: a run starts past the last target";
  if (run != header.runs) return "paths.rows: a row's upper bits have fewer ones than runs";
  return nullptr;
}

}  // namespace ctex::detail

// Over 400 lines: the PNG and TIFF encoders share their deflate and checksum core.
// Fast PNG and TIFF encoders (synthetic/image_files.h): PNG (ISO/IEC 15948), TIFF 6.0 with Adobe
// deflate, zlib streams (RFC 1950) of deflate blocks with dynamic Huffman codes (RFC 1951).

#include "cairn/datasets/synthetic/image_files.h"

#include <algorithm>
#include <array>
#include <cstdio>
#include <cstring>
#include <utility>

#include "cairn/graph/error.h"

namespace cairn::synthetic {
namespace {

using Bytes = std::vector<std::uint8_t>;

// An append-only byte buffer that keeps its storage: the encoders' scratch is thread_local, so that
// a sequence of frames neither zero-fills nor page-faults fresh megabytes for every image.
struct ByteBuffer {
  Bytes storage;
  std::size_t size = 0;
  // Room for `extra` more bytes at data() + size.
  std::uint8_t* Reserve(std::size_t extra) {
    if (size + extra > storage.size()) storage.resize(std::max(size + extra, 2 * storage.size()));
    return storage.data() + size;
  }
  std::uint8_t* data() { return storage.data(); }
};

// ------------------------------------------------------------------ checksums

struct CrcTables {
  std::uint32_t t[8][256];
};

const CrcTables& Crc() {
  static const CrcTables kTables = [] {
    CrcTables c{};
    for (std::uint32_t i = 0; i < 256; ++i) {
      std::uint32_t r = i;
      for (int k = 0; k < 8; ++k) r = (r >> 1) ^ (0xEDB88320u & (0u - (r & 1u)));
      c.t[0][i] = r;
    }
    for (int s = 1; s < 8; ++s)
      for (int i = 0; i < 256; ++i)
        c.t[s][i] = (c.t[s - 1][i] >> 8) ^ c.t[0][c.t[s - 1][i] & 0xFFu];
    return c;
  }();
  return kTables;
}

std::uint32_t Load32(const std::uint8_t* p) {
  return static_cast<std::uint32_t>(p[0]) | static_cast<std::uint32_t>(p[1]) << 8 |
         static_cast<std::uint32_t>(p[2]) << 16 | static_cast<std::uint32_t>(p[3]) << 24;
}

// CRC-32 of the PNG chunks, slicing by 8 bytes.
std::uint32_t Crc32(std::uint32_t crc, const std::uint8_t* p, std::size_t n) {
  const CrcTables& c = Crc();
  crc = ~crc;
  for (; n >= 8; p += 8, n -= 8) {
    const std::uint32_t lo = Load32(p) ^ crc, hi = Load32(p + 4);
    crc = c.t[7][lo & 0xFFu] ^ c.t[6][(lo >> 8) & 0xFFu] ^ c.t[5][(lo >> 16) & 0xFFu] ^
          c.t[4][lo >> 24] ^ c.t[3][hi & 0xFFu] ^ c.t[2][(hi >> 8) & 0xFFu] ^
          c.t[1][(hi >> 16) & 0xFFu] ^ c.t[0][hi >> 24];
  }
  for (; n > 0; --n) crc = (crc >> 8) ^ c.t[0][(crc ^ *p++) & 0xFFu];
  return ~crc;
}

// Adler-32 of a zlib stream's uncompressed data.
std::uint32_t Adler32(const std::uint8_t* p, std::size_t n) {
  std::uint32_t a = 1, b = 0;
  while (n > 0) {
    // 5552: the most bytes before b can overflow 32 bits.
    const std::size_t chunk = std::min<std::size_t>(n, 5552);
    n -= chunk;
    for (std::size_t i = 0; i < chunk; ++i) {
      a += p[i];
      b += a;
    }
    p += chunk;
    a %= 65521u;
    b %= 65521u;
  }
  return b << 16 | a;
}

// ------------------------------------------------------------------ deflate

// Bits are packed from the least significant end (RFC 1951 3.1.1). Branch-free: every Put stores
// the 8-byte accumulator and advances by the whole bytes in it (a flush test per token mispredicts
// often). The caller reserves room, including 8 bytes of slack at the end.
class BitWriter {
 public:
  explicit BitWriter(std::uint8_t* out) : out_(out) {}
  // count <= 32.
  void Put(std::uint64_t bits, int count) {
    acc_ |= bits << filled_;
    filled_ += count;
    for (int k = 0; k < 8; ++k) out_[k] = static_cast<std::uint8_t>(acc_ >> (8 * k));  // one store
    const int whole = filled_ >> 3;
    out_ += whole;
    acc_ >>= 8 * whole;  // filled_ < 8 + 32 here: whole <= 4
    filled_ &= 7;
  }
  // Pads to a byte boundary; returns the end of the written bytes.
  std::uint8_t* Finish() {
    if (filled_ > 0) *out_++ = static_cast<std::uint8_t>(acc_);
    filled_ = 0;
    acc_ = 0;
    return out_;
  }

 private:
  std::uint8_t* out_;
  std::uint64_t acc_ = 0;
  int filled_ = 0;  // bits in acc_, < 8 between calls
};

constexpr int kLitLenSymbols = 286, kEndOfBlock = 256;
// Input bytes per deflate block (each block has its own Huffman codes).
constexpr std::size_t kBlockBytes = 1 << 17;
// Runs shorter than this are sent as literals: a match costs its length code, extra bits and a
// distance bit, about as much as four literals of a frequent byte.
constexpr std::size_t kMinRun = 4;

struct LengthCode {
  std::uint16_t symbol = 0;
  std::uint8_t extra_bits = 0;
  std::uint16_t extra = 0;
};

// Match length 3..258 -> length symbol (257..285) and extra bits.
const std::array<LengthCode, 259>& LengthCodes() {
  static const std::array<LengthCode, 259> kTable = [] {
    std::array<LengthCode, 259> t{};
    constexpr int kBase[29] = {3,  4,  5,  6,  7,  8,  9,  10, 11,  13,  15,  17,  19,  23, 27,
                               31, 35, 43, 51, 59, 67, 83, 99, 115, 131, 163, 195, 227, 258};
    constexpr int kExtra[29] = {0, 0, 0, 0, 0, 0, 0, 0, 1, 1, 1, 1, 2, 2, 2,
                                2, 3, 3, 3, 3, 4, 4, 4, 4, 5, 5, 5, 5, 0};
    for (int s = 0; s < 29; ++s) {
      // 284 covers 227..257 only: 258 has its own symbol, 285.
      const int last = s == 28 ? 258 : std::min(257, kBase[s] + (1 << kExtra[s]) - 1);
      for (int len = kBase[s]; len <= last; ++len)
        t[len] = {static_cast<std::uint16_t>(257 + s), static_cast<std::uint8_t>(kExtra[s]),
                  static_cast<std::uint16_t>(len - kBase[s])};
    }
    return t;
  }();
  return kTable;
}

// Huffman code lengths of at most max_bits for the frequencies (0 for unused symbols), n <= 286.
// The symbols sorted by frequency are merged with the two-queue method (the merged nodes come out
// in order, so no heap is needed); lengths over max_bits are then folded back into a complete code
// (the method of miniz's tdefl_huffman_enforce_max_code_size) and handed out in order of
// decreasing frequency. A single used symbol gets length 1. Fixed-size arrays: this runs for every
// deflate block.
void HuffmanLengths(const std::uint32_t* freq, int n, int max_bits, std::uint8_t* lengths) {
  constexpr int kMaxSymbols = kLitLenSymbols;
  std::fill(lengths, lengths + n, 0);
  std::array<std::pair<std::uint32_t, int>, kMaxSymbols> leaves;  // (frequency, symbol)
  int m = 0;
  for (int i = 0; i < n; ++i)
    if (freq[i] > 0) leaves[m++] = {freq[i], i};
  if (m == 0) return;
  if (m == 1) {
    lengths[leaves[0].second] = 1;
    return;
  }
  std::sort(leaves.begin(), leaves.begin() + m);
  // Nodes 0 .. m-1 are the leaves in order, m .. 2m-2 the merged nodes in order of creation.
  std::array<std::uint64_t, 2 * kMaxSymbols> weight;
  std::array<int, 2 * kMaxSymbols> parent;
  for (int i = 0; i < m; ++i) weight[i] = leaves[i].first;
  int next_leaf = 0, next_node = m, created = m;
  auto take = [&] {
    if (next_node < created && (next_leaf >= m || weight[next_node] < weight[next_leaf]))
      return next_node++;
    return next_leaf++;
  };
  while (created < 2 * m - 1) {
    const int a = take(), b = take();
    weight[created] = weight[a] + weight[b];
    parent[a] = parent[b] = created++;
  }
  // Parents come after their children: depths from the root (the last node) down.
  std::array<int, 2 * kMaxSymbols> depth;
  depth[2 * m - 2] = 0;
  for (int i = 2 * m - 3; i >= 0; --i) depth[i] = depth[parent[i]] + 1;
  std::array<int, kMaxSymbols + 1> count{};
  for (int i = 0; i < m; ++i) ++count[std::min(depth[i], max_bits + 1)];
  for (int len = max_bits + 1; len <= kMaxSymbols; ++len) {
    count[max_bits] += count[len];
    count[len] = 0;
  }
  std::uint32_t total = 0;
  for (int len = 1; len <= max_bits; ++len)
    total += static_cast<std::uint32_t>(count[len]) << (max_bits - len);
  while (total != (1u << max_bits)) {
    --count[max_bits];
    for (int len = max_bits - 1; len > 0; --len)
      if (count[len] > 0) {
        --count[len];
        count[len + 1] += 2;
        break;
      }
    --total;
  }
  // The most frequent symbols (the end of `leaves`) get the shortest codes.
  int len = 1;
  for (int i = m - 1; i >= 0; --i) {
    while (count[len] == 0) ++len;
    lengths[leaves[i].second] = static_cast<std::uint8_t>(len);
    --count[len];
  }
}

// Canonical codes for the lengths (RFC 1951 3.2.2), bit-reversed for LSB-first output.
void CanonicalCodes(const std::uint8_t* lengths, int n, std::uint16_t* codes) {
  int count[16] = {};
  for (int i = 0; i < n; ++i) ++count[lengths[i]];
  count[0] = 0;
  int next[16] = {};
  int code = 0;
  for (int bits = 1; bits < 16; ++bits) {
    code = (code + count[bits - 1]) << 1;
    next[bits] = code;
  }
  for (int i = 0; i < n; ++i) {
    const int len = lengths[i];
    if (len == 0) {
      codes[i] = 0;
      continue;
    }
    int c = next[len]++, reversed = 0;
    for (int k = 0; k < len; ++k, c >>= 1) reversed = (reversed << 1) | (c & 1);
    codes[i] = static_cast<std::uint16_t>(reversed);
  }
}

// A token is a literal byte (< 256) or 256 + the length of a run (a match at distance 1); a block
// of literals only may pass its bytes as the tokens.
template <typename Token>
void EncodeBlock(const Token* tokens, std::size_t count, const std::uint32_t* freq, bool last,
                 BitWriter* out) {
  std::uint8_t lit_len[kLitLenSymbols];
  std::uint16_t lit_code[kLitLenSymbols];
  HuffmanLengths(freq, kLitLenSymbols, 15, lit_len);
  CanonicalCodes(lit_len, kLitLenSymbols, lit_code);
  // One distance code, distance 1 (code 0), of one bit: the single-code case RFC 1951 allows.
  const std::uint8_t dist_len[1] = {1};
  int hlit = kLitLenSymbols;
  while (hlit > 257 && lit_len[hlit - 1] == 0) --hlit;

  // The code lengths, run-length coded with the code-length alphabet (16: repeat the previous 3-6
  // times, 17: 3-10 zeros, 18: 11-138 zeros).
  std::vector<std::uint8_t> all(lit_len, lit_len + hlit);
  all.push_back(dist_len[0]);
  struct ClToken {
    std::uint8_t symbol, extra_bits, extra;
  };
  std::vector<ClToken> cl;
  for (std::size_t i = 0; i < all.size();) {
    const std::uint8_t len = all[i];
    std::size_t run = 1;
    while (i + run < all.size() && all[i + run] == len) ++run;
    std::size_t left = run;
    if (len == 0) {
      for (; left >= 11;) {
        const std::size_t k = std::min<std::size_t>(left, 138);
        cl.push_back({18, 7, static_cast<std::uint8_t>(k - 11)});
        left -= k;
      }
      if (left >= 3) {
        cl.push_back({17, 3, static_cast<std::uint8_t>(left - 3)});
        left = 0;
      }
      for (; left > 0; --left) cl.push_back({0, 0, 0});
    } else {
      cl.push_back({len, 0, 0});
      for (--left; left >= 3;) {
        const std::size_t k = std::min<std::size_t>(left, 6);
        cl.push_back({16, 2, static_cast<std::uint8_t>(k - 3)});
        left -= k;
      }
      for (; left > 0; --left) cl.push_back({len, 0, 0});
    }
    i += run;
  }
  std::uint32_t cl_freq[19] = {};
  for (const ClToken& t : cl) ++cl_freq[t.symbol];
  // The code-length code must be complete: with one symbol in use, add a second (never sent).
  if (std::count_if(cl_freq, cl_freq + 19, [](std::uint32_t f) { return f > 0; }) < 2)
    ++cl_freq[cl_freq[0] ? 1 : 0];
  std::uint8_t cl_len[19];
  std::uint16_t cl_code[19];
  HuffmanLengths(cl_freq, 19, 7, cl_len);
  CanonicalCodes(cl_len, 19, cl_code);
  constexpr int kClOrder[19] = {16, 17, 18, 0, 8, 7, 9, 6, 10, 5, 11, 4, 12, 3, 13, 2, 14, 1, 15};
  int hclen = 19;
  while (hclen > 4 && cl_len[kClOrder[hclen - 1]] == 0) --hclen;

  out->Put(last ? 1 : 0, 1);
  out->Put(2, 2);  // dynamic Huffman codes
  out->Put(static_cast<std::uint64_t>(hlit - 257), 5);
  out->Put(0, 5);  // HDIST - 1: one distance code
  out->Put(static_cast<std::uint64_t>(hclen - 4), 4);
  for (int i = 0; i < hclen; ++i) out->Put(cl_len[kClOrder[i]], 3);
  for (const ClToken& t : cl) {
    out->Put(cl_code[t.symbol], cl_len[t.symbol]);
    if (t.extra_bits) out->Put(t.extra, t.extra_bits);
  }

  // Bits and bit counts of every token: a literal's code, or a run's length code, extra bits and
  // the one-bit distance code (0).
  std::uint32_t token_bits[256 + 259];
  std::uint8_t token_count[256 + 259];
  for (int b = 0; b < 256; ++b) {
    token_bits[b] = lit_code[b];
    token_count[b] = lit_len[b];
  }
  const auto& lengths = LengthCodes();
  for (int len = 3; len <= 258; ++len) {
    const LengthCode& lc = lengths[len];
    const int n = lit_len[lc.symbol];
    token_bits[256 + len] = lit_code[lc.symbol] | static_cast<std::uint32_t>(lc.extra) << n;
    // + 1: the distance code, a single 0 bit.
    token_count[256 + len] = static_cast<std::uint8_t>(n + lc.extra_bits + 1);
  }
  // A local copy of the writer: its bytes are stored through a uint8_t pointer, which may alias
  // anything reachable (a member of *out, the tokens), and would force a reload of the writer's
  // state after every byte stored.
  BitWriter local = *out;
  for (std::size_t i = 0; i < count; ++i) local.Put(token_bits[tokens[i]], token_count[tokens[i]]);
  local.Put(lit_code[kEndOfBlock], lit_len[kEndOfBlock]);
  *out = local;
}

// A zlib stream of `data`, appended to `out`. With `runs`, runs of a repeated byte become matches
// at distance 1: that is what shrinks the TIFFs (predicted ids and depths are mostly zeros) and the
// masks, while the filtered PNG rows of noisy images have too few runs to pay for the search
// (measured: the files came out no smaller, the depth PNG even 3 % larger, at 20-30 % more time).
void Deflate(const std::uint8_t* data, std::size_t n, bool runs, ByteBuffer* out) {
  // Worst case per token 15 + 5 + 1 bits, at most one token per byte; plus block headers.
  std::uint8_t* const start = out->Reserve(2 + n * 3 + (n / kBlockBytes + 1) * 512 + 16);
  std::uint8_t* p = start;
  *p++ = 0x78;  // deflate, 32 KiB window
  *p++ = 0x01;  // fastest level; (0x78 << 8 | 0x01) % 31 == 0
  BitWriter bits(p);
  thread_local std::vector<std::uint16_t> token_storage(kBlockBytes);
  std::uint16_t* const tokens = token_storage.data();
  const auto& lengths = LengthCodes();
  std::size_t i = 0;
  do {
    const std::size_t end = std::min(n, i + kBlockBytes);
    std::uint32_t freq[kLitLenSymbols] = {};
    if (!runs) {
      // Literals only: the block is its own token list. Four histograms, so that repeated bytes
      // do not wait on each other's increments.
      std::uint32_t part[4][256] = {};
      std::size_t k = i;
      for (; k + 4 <= end; k += 4) {
        ++part[0][data[k]];
        ++part[1][data[k + 1]];
        ++part[2][data[k + 2]];
        ++part[3][data[k + 3]];
      }
      for (; k < end; ++k) ++part[0][data[k]];
      for (int b = 0; b < 256; ++b) freq[b] = part[0][b] + part[1][b] + part[2][b] + part[3][b];
      freq[kEndOfBlock] = 1;
      EncodeBlock(data + i, end - i, freq, end >= n, &bits);
      i = end;
      continue;
    }
    std::size_t count = 0;
    while (i < end) {
      const std::uint8_t b = data[i];
      if (i > 0 && b == data[i - 1]) {
        const std::size_t limit = std::min<std::size_t>(258, end - i);
        std::size_t run = 1;
        // Eight bytes at a time while they all equal b (the long zero runs of predicted ids).
        const std::uint64_t pattern = 0x0101010101010101ULL * b;
        while (run + 8 <= limit) {
          std::uint64_t word;
          std::memcpy(&word, data + i + run, 8);
          if (word != pattern) break;
          run += 8;
        }
        while (run < limit && data[i + run] == b) ++run;
        if (run >= kMinRun) {
          tokens[count++] = static_cast<std::uint16_t>(256 + run);
          ++freq[lengths[run].symbol];
          i += run;
          continue;
        }
      }
      tokens[count++] = b;
      ++freq[b];
      ++i;
    }
    freq[kEndOfBlock] = 1;
    EncodeBlock(tokens, count, freq, i >= n, &bits);
  } while (i < n);
  p = bits.Finish();
  const std::uint32_t adler = Adler32(data, n);
  for (int k = 3; k >= 0; --k) *p++ = static_cast<std::uint8_t>(adler >> (8 * k));
  out->size += static_cast<std::size_t>(p - start);
}

// ------------------------------------------------------------------ PNG

void Put32BE(Bytes* out, std::uint32_t v) {
  for (int k = 3; k >= 0; --k) out->push_back(static_cast<std::uint8_t>(v >> (8 * k)));
}

void Chunk(Bytes* out, const char type[4], const std::uint8_t* data, std::size_t n) {
  Put32BE(out, static_cast<std::uint32_t>(n));
  const std::size_t at = out->size();
  out->insert(out->end(), type, type + 4);
  out->insert(out->end(), data, data + n);
  Put32BE(out, Crc32(0, out->data() + at, n + 4));
}

inline std::uint8_t Paeth(int a, int b, int c) {
  const int pa = std::abs(b - c), pb = std::abs(a - c), pc = std::abs(a + b - 2 * c);
  return static_cast<std::uint8_t>(pa <= pb && pa <= pc ? a : (pb <= pc ? b : c));
}

// One filtered scanline (the filter byte first); `prior` is the previous row (zeros for the first).
void FilterRow(PngFilter filter, const std::uint8_t* row, const std::uint8_t* prior, std::size_t n,
               std::size_t bpp, std::uint8_t* out) {
  *out++ = static_cast<std::uint8_t>(filter);
  switch (filter) {
    case PngFilter::kNone:
      std::memcpy(out, row, n);
      break;
    case PngFilter::kSub:
      for (std::size_t x = 0; x < n; ++x)
        out[x] = static_cast<std::uint8_t>(row[x] - (x >= bpp ? row[x - bpp] : 0));
      break;
    case PngFilter::kUp:
      for (std::size_t x = 0; x < n; ++x) out[x] = static_cast<std::uint8_t>(row[x] - prior[x]);
      break;
    case PngFilter::kAverage:
      for (std::size_t x = 0; x < n; ++x)
        out[x] =
            static_cast<std::uint8_t>(row[x] - (((x >= bpp ? row[x - bpp] : 0) + prior[x]) >> 1));
      break;
    case PngFilter::kPaeth:
      for (std::size_t x = 0; x < bpp && x < n; ++x)
        out[x] = static_cast<std::uint8_t>(row[x] - prior[x]);
      for (std::size_t x = bpp; x < n; ++x)
        out[x] = static_cast<std::uint8_t>(row[x] - Paeth(row[x - bpp], prior[x], prior[x - bpp]));
      break;
  }
}

std::string TypeText(const cv::Mat& image) {
  return "depth " + std::to_string(image.depth()) + ", " + std::to_string(image.channels()) +
         " channel(s)";
}

// ------------------------------------------------------------------ TIFF

// Horizontal differencing of a row of samples (TIFF predictor 2), in the host's byte order, which
// is the file's (little-endian, as cv::Mat on every platform OpenCV supports).
template <typename Sample>
void HorizontalDifference(const std::uint8_t* src, std::size_t width, std::uint8_t* dst) {
  Sample previous = 0;
  for (std::size_t x = 0; x < width; ++x) {
    Sample v;
    std::memcpy(&v, src + sizeof(Sample) * x, sizeof(Sample));
    const Sample d = static_cast<Sample>(v - previous);
    std::memcpy(dst + sizeof(Sample) * x, &d, sizeof(Sample));
    previous = v;
  }
}

void Put16LE(Bytes* out, std::uint16_t v) {
  out->push_back(static_cast<std::uint8_t>(v));
  out->push_back(static_cast<std::uint8_t>(v >> 8));
}
void Put32LE(Bytes* out, std::uint32_t v) {
  for (int k = 0; k < 4; ++k) out->push_back(static_cast<std::uint8_t>(v >> (8 * k)));
}

void WriteBytes(const std::string& path, const Bytes& bytes) {
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (!f) throw InputError(path + ": cannot write image");
  const bool ok = std::fwrite(bytes.data(), 1, bytes.size(), f) == bytes.size();
  if (std::fclose(f) != 0 || !ok) throw InputError(path + ": error while writing image");
}

}  // namespace

std::vector<std::uint8_t> EncodePng(const cv::Mat& image, PngFilter filter, PngContent content) {
  const int type = image.type();
  if (type != CV_8UC1 && type != CV_8UC3 && type != CV_16UC1)
    throw InputError("PNG: unsupported image type (" + TypeText(image) +
                     "; need 8-bit grey or BGR, or 16-bit grey)");
  if (image.empty()) throw InputError("PNG: empty image");
  const std::size_t W = static_cast<std::size_t>(image.cols),
                    H = static_cast<std::size_t>(image.rows);
  const std::size_t bpp = image.elemSize(), row_bytes = W * bpp;
  // Rows in PNG byte order (RGB, 16-bit big-endian) for the types that need it.
  Bytes converted(type == CV_8UC1 ? 0 : 2 * row_bytes), zeros(row_bytes, 0);
  thread_local ByteBuffer filtered_buffer;
  filtered_buffer.size = 0;
  std::uint8_t* const filtered = filtered_buffer.Reserve(H * (row_bytes + 1));
  for (std::size_t y = 0; y < H; ++y) {
    const std::uint8_t* src = image.ptr<std::uint8_t>(static_cast<int>(y));
    const std::uint8_t* row = src;
    if (type != CV_8UC1) {
      std::uint8_t* dst = converted.data() + (y & 1) * row_bytes;
      if (type == CV_8UC3) {
        for (std::size_t x = 0; x < row_bytes; x += 3) {
          dst[x] = src[x + 2];
          dst[x + 1] = src[x + 1];
          dst[x + 2] = src[x];
        }
      } else {
        for (std::size_t x = 0; x < row_bytes; x += 2) {
          dst[x] =
              src[x +
                  1];  // little-endian memory: cv::Mat's CV_16U on every platform OpenCV runs on
          dst[x + 1] = src[x];
        }
      }
      row = dst;
    }
    const std::uint8_t* prior = y == 0            ? zeros.data()
                                : type == CV_8UC1 ? image.ptr<std::uint8_t>(static_cast<int>(y - 1))
                                                  : converted.data() + ((y - 1) & 1) * row_bytes;
    FilterRow(filter, row, prior, row_bytes, bpp, filtered + y * (row_bytes + 1));
  }

  thread_local ByteBuffer zlib;
  zlib.size = 0;
  Deflate(filtered, H * (row_bytes + 1), /*runs=*/content == PngContent::kFlat, &zlib);
  Bytes png{0x89, 'P', 'N', 'G', '\r', '\n', 0x1A, '\n'};
  png.reserve(zlib.size + 64);
  std::uint8_t ihdr[13];
  for (int k = 0; k < 4; ++k) {
    ihdr[k] = static_cast<std::uint8_t>(W >> (8 * (3 - k)));
    ihdr[4 + k] = static_cast<std::uint8_t>(H >> (8 * (3 - k)));
  }
  ihdr[8] = type == CV_16UC1 ? 16 : 8;  // bit depth
  ihdr[9] = type == CV_8UC3 ? 2 : 0;    // colour type: RGB or grey
  ihdr[10] = ihdr[11] = ihdr[12] = 0;   // deflate, adaptive filtering, no interlace
  Chunk(&png, "IHDR", ihdr, sizeof ihdr);
  Chunk(&png, "IDAT", zlib.data(), zlib.size);
  Chunk(&png, "IEND", nullptr, 0);
  return png;
}

std::vector<std::uint8_t> EncodeTiff(const cv::Mat& image) {
  const int depth = image.depth();
  if (image.channels() != 1 ||
      (depth != CV_8U && depth != CV_16U && depth != CV_32S && depth != CV_32F))
    throw InputError("TIFF: unsupported image type (" + TypeText(image) +
                     "; need one channel of 8 or 16 bit unsigned, "
                     "32-bit signed or float)");
  if (image.empty()) throw InputError("TIFF: empty image");
  const std::uint32_t W = static_cast<std::uint32_t>(image.cols),
                      H = static_cast<std::uint32_t>(image.rows);
  const std::size_t bytes = image.elemSize(), row_bytes = W * bytes;
  const bool is_float = depth == CV_32F;
  // One strip: every strip is a zlib stream of its own with its own Huffman codes, and readers
  // (libtiff, cv::imread) take any strip size.
  const std::uint32_t rows_per_strip = H, strips = 1;

  // Strips after the 8-byte header, the directory at the end.
  thread_local ByteBuffer strip_data;
  strip_data.size = 0;
  constexpr std::uint32_t kHeaderBytes = 8;
  std::vector<std::uint32_t> offsets, counts;
  thread_local Bytes predicted;
  std::vector<std::uint8_t> planes(row_bytes);
  for (std::uint32_t s = 0; s < strips; ++s) {
    const std::uint32_t y0 = s * rows_per_strip, y1 = std::min(H, y0 + rows_per_strip);
    if (predicted.size() < (y1 - y0) * row_bytes) predicted.resize((y1 - y0) * row_bytes);
    for (std::uint32_t y = y0; y < y1; ++y) {
      const std::uint8_t* src = image.ptr<std::uint8_t>(static_cast<int>(y));
      std::uint8_t* dst = predicted.data() + (y - y0) * row_bytes;
      if (is_float) {
        // Floating-point predictor (predictor 3): the bytes of the row regrouped most significant
        // first, then byte-wise differences along the row.
        for (std::size_t x = 0; x < W; ++x) {
          const std::uint32_t v = Load32(src + 4 * x);  // little-endian, like cv::Mat's floats
          planes[x] = static_cast<std::uint8_t>(v >> 24);
          planes[W + x] = static_cast<std::uint8_t>(v >> 16);
          planes[2 * W + x] = static_cast<std::uint8_t>(v >> 8);
          planes[3 * W + x] = static_cast<std::uint8_t>(v);
        }
        dst[0] = planes[0];
        for (std::size_t i = 1; i < row_bytes; ++i)
          dst[i] = static_cast<std::uint8_t>(planes[i] - planes[i - 1]);
      } else if (bytes == 1) {
        HorizontalDifference<std::uint8_t>(src, W, dst);
      } else if (bytes == 2) {
        HorizontalDifference<std::uint16_t>(src, W, dst);
      } else {
        HorizontalDifference<std::uint32_t>(src, W, dst);
      }
    }
    offsets.push_back(kHeaderBytes + static_cast<std::uint32_t>(strip_data.size));
    Deflate(predicted.data(), (y1 - y0) * row_bytes, /*runs=*/true, &strip_data);
    counts.push_back(kHeaderBytes + static_cast<std::uint32_t>(strip_data.size) - offsets.back());
  }
  Bytes tiff{'I', 'I', 42, 0, 0, 0, 0, 0};
  tiff.reserve(kHeaderBytes + strip_data.size + 256 + 8 * strips);
  tiff.insert(tiff.end(), strip_data.data(), strip_data.data() + strip_data.size);
  if (tiff.size() & 1) tiff.push_back(0);  // word-aligned directory

  // Entries (tag order): tag, type (3 SHORT, 4 LONG), count, value or offset. Arrays after the IFD.
  const std::uint16_t kShort = 3, kLong = 4;
  struct Entry {
    std::uint16_t tag, type;
    std::uint32_t count, value;
  };
  const std::uint16_t sample_format = is_float ? 3 : depth == CV_32S ? 2 : 1;
  const std::uint32_t ifd = static_cast<std::uint32_t>(tiff.size());
  const std::vector<Entry> entries0{{256, kLong, 1, W},
                                    {257, kLong, 1, H},
                                    {258, kShort, 1, static_cast<std::uint32_t>(8 * bytes)},
                                    {259, kShort, 1, 8},  // Adobe deflate
                                    {262, kShort, 1, 1},  // black is zero
                                    {273, kLong, strips, 0},
                                    {277, kShort, 1, 1},
                                    {278, kLong, 1, rows_per_strip},
                                    {279, kLong, strips, 0},
                                    {284, kShort, 1, 1},  // contiguous samples
                                    {317, kShort, 1, is_float ? 3u : 2u},
                                    {339, kShort, 1, sample_format}};
  std::vector<Entry> entries = entries0;
  const std::uint32_t arrays = ifd + 2 + 12 * static_cast<std::uint32_t>(entries.size()) + 4;
  for (Entry& e : entries) {
    if (e.tag == 273) e.value = strips == 1 ? offsets[0] : arrays;
    if (e.tag == 279) e.value = strips == 1 ? counts[0] : arrays + 4 * strips;
  }
  Put16LE(&tiff, static_cast<std::uint16_t>(entries.size()));
  for (const Entry& e : entries) {
    Put16LE(&tiff, e.tag);
    Put16LE(&tiff, e.type);
    Put32LE(&tiff, e.count);
    if (e.type == kShort && e.count == 1) {
      Put16LE(&tiff, static_cast<std::uint16_t>(e.value));  // left-justified in the 4-byte field
      Put16LE(&tiff, 0);
    } else {
      Put32LE(&tiff, e.value);
    }
  }
  Put32LE(&tiff, 0);  // no further directory
  if (strips > 1) {
    for (std::uint32_t o : offsets) Put32LE(&tiff, o);
    for (std::uint32_t c : counts) Put32LE(&tiff, c);
  }
  for (int k = 0; k < 4; ++k) tiff[4 + k] = static_cast<std::uint8_t>(ifd >> (8 * k));
  return tiff;
}

void WritePng(const std::string& path, const cv::Mat& image, PngFilter filter, PngContent content) {
  Bytes bytes;
  try {
    bytes = EncodePng(image, filter, content);
  } catch (const InputError& e) {
    throw InputError(path + ": " + e.what());
  }
  WriteBytes(path, bytes);
}

void WriteTiff(const std::string& path, const cv::Mat& image) {
  Bytes bytes;
  try {
    bytes = EncodeTiff(image);
  } catch (const InputError& e) {
    throw InputError(path + ": " + e.what());
  }
  WriteBytes(path, bytes);
}

}  // namespace cairn::synthetic

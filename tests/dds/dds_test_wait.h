#pragma once
// Bounded waiting for samples in the DDS tests: generous timeouts, never a sleep as an assertion.

#include <chrono>
#include <cstddef>
#include <utility>
#include <vector>

#include "cairn/dds/conversions.h"
#include "cairn/dds/reader.h"
#include "cairn/dds/waitset.h"

namespace cairn::dds::test {

// Long enough for a loaded 2-core machine; a passing test returns as soon as the data is there.
inline constexpr std::chrono::seconds kTimeout(60);

// Takes samples from `reader` (converted with FromIdl) until `count` arrived or `timeout`
// passed; returns what arrived.
template <class Msg>
auto TakeRecords(const Participant& participant, const Reader<Msg>& reader, std::size_t count,
                 std::chrono::milliseconds timeout = kTimeout) {
  using Record = decltype(FromIdl(std::declval<const Msg&>()));
  std::vector<Record> records;
  WaitSet waitset(participant);
  waitset.Attach(reader, 1);
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (records.size() < count) {
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(
        deadline - std::chrono::steady_clock::now());
    if (left.count() <= 0) break;
    waitset.Wait(left);
    const Loan<Msg> loan = reader.Take();
    loan.ForEachValid([&](const Msg& m) { records.push_back(FromIdl(m)); });
  }
  return records;
}

}  // namespace cairn::dds::test

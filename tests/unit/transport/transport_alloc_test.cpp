// The real-time side of the transport: taking a RobotState or a JointCommand into a sample
// reserved to its bounds, and writing one (asynchronous publish mode of the profiles), allocate
// nothing on the calling thread (Fast DDS's own threads may).

#include <gtest/gtest.h>

#include <chrono>

#include "alloc_counter.hpp"
#include "clearance/transport/participant.hpp"
#include "clearance/transport/reader.hpp"
#include "clearance/transport/writer.hpp"
#include "test_domain.hpp"

namespace clearance {
namespace {

using namespace std::chrono_literals;

template <class Msg>
void fill(Msg& m, std::uint64_t seq);

template <>
void fill(msg::RobotState& m, std::uint64_t seq) {
  m.seq(seq);
  m.q().assign(128, 0.5 * static_cast<double>(seq));  // the IDL bound: the largest sample
  m.v().assign(128, -1.0);
}

template <>
void fill(msg::JointCommand& m, std::uint64_t seq) {
  m.seq(seq);
  m.state_seq(seq);
  m.v().assign(128, 0.25);
}

/// Takes `rounds` samples and returns the allocations of take() and write() on this thread.
template <class Msg>
std::pair<std::size_t, std::size_t> allocationsOfTakeAndWrite(int domain_index, int rounds) {
  const int domain = testing::testDomain(domain_index);
  transport::Participant a(testing::testQosProfiles(), domain, "alloc_writer");
  transport::Participant b(testing::testQosProfiles(), domain, "alloc_reader");
  transport::Writer<Msg> writer(a);
  transport::Reader<Msg> reader(b);
  EXPECT_TRUE(writer.waitForMatch(1, 10s));
  EXPECT_TRUE(reader.waitForMatch(1, 10s));

  Msg sent;
  Msg received;
  transport::reserveToBounds(received);
  std::size_t take_allocations = 0;
  std::size_t write_allocations = 0;
  for (int k = 0; k <= rounds; ++k) {
    fill(sent, static_cast<std::uint64_t>(k + 1));
    testing::ThreadAllocationScope write_scope;
    EXPECT_TRUE(writer.write(sent));
    if (k > 0) write_allocations += write_scope.allocations();  // k = 0 warms up
    EXPECT_TRUE(reader.waitForData(5s)) << k;
    testing::ThreadAllocationScope take_scope;
    const bool taken = reader.take(received);
    if (k > 0) take_allocations += take_scope.allocations();
    EXPECT_TRUE(taken) << k;
    EXPECT_EQ(received.seq(), sent.seq());
  }
  return {take_allocations, write_allocations};
}

TEST(TransportAllocations, RobotStateTakeAndWriteAllocateNothing) {
  const auto [take, write] = allocationsOfTakeAndWrite<msg::RobotState>(11, 50);
  EXPECT_EQ(take, 0u);
  EXPECT_EQ(write, 0u);
}

TEST(TransportAllocations, JointCommandTakeAndWriteAllocateNothing) {
  const auto [take, write] = allocationsOfTakeAndWrite<msg::JointCommand>(12, 50);
  EXPECT_EQ(take, 0u);
  EXPECT_EQ(write, 0u);
}

}  // namespace
}  // namespace clearance

// `clearance shm clean`, through the real binary: the ports Fast DDS 2.9 leaves without their
// lock file after a crash (services/cli/shm_clean.hpp) are removed with their mutex; a port a
// live process maps, or whose lock a live process holds, stays. The files are made here under
// port numbers above Fast DDS's range (a port is 16 bits), so no run's files are touched; the
// real leftovers of a `kill -9` are tested in tests/integration/fault_test.cpp.

#include <fcntl.h>
#include <sys/file.h>
#include <sys/mman.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <set>

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "shared_data.hpp"

namespace clearance {
namespace {

namespace fs = std::filesystem;

const fs::path kShm = "/dev/shm";

void touch(const std::string& name) {
  std::ofstream(kShm / name) << std::string(64, '\0');
}

TEST(ShmCleanCli, RemovesOrphanPortsAndKeepsThoseInUse) {
  const std::string orphan = "fastrtps_port99901", mapped = "fastrtps_port99903",
                    locked = "fastrtps_port99905";
  for (const auto& p : {orphan, mapped, locked}) {
    touch(p);
    touch("sem." + p + "_mutex");
  }
  touch(locked + "_el");
  // This process maps one port and holds the other's lock, as a live peer and a live listener do.
  const int mapped_fd = ::open((kShm / mapped).c_str(), O_RDWR);
  ASSERT_GE(mapped_fd, 0);
  void* view = ::mmap(nullptr, 64, PROT_READ, MAP_SHARED, mapped_fd, 0);
  ASSERT_NE(view, MAP_FAILED);
  ::close(mapped_fd);
  const int lock_fd = ::open((kShm / (locked + "_el")).c_str(), O_RDWR);
  ASSERT_GE(lock_fd, 0);
  ASSERT_EQ(::flock(lock_fd, LOCK_EX | LOCK_NB), 0);

  const auto r = testing::runCommand(testing::cliPath() + " shm clean --json");
  ::munmap(view, 64);
  ::close(lock_fd);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto out = nlohmann::json::parse(r.output);
  std::set<std::string> reported;
  for (const auto& p : out.at("orphan_ports"))
    reported.insert(p.get<std::string>());
  EXPECT_TRUE(reported.count(orphan)) << r.output;
  EXPECT_FALSE(reported.count(mapped)) << r.output;
  EXPECT_FALSE(reported.count(locked)) << r.output;
  EXPECT_GE(out.at("unreadable_processes").get<int>(), 0) << r.output;
  EXPECT_FALSE(fs::exists(kShm / orphan));
  EXPECT_FALSE(fs::exists(kShm / ("sem." + orphan + "_mutex")));
  EXPECT_FALSE(fs::exists(kShm / (orphan + "_el")));
  EXPECT_TRUE(fs::exists(kShm / mapped));
  EXPECT_TRUE(fs::exists(kShm / locked));
  EXPECT_TRUE(fs::exists(kShm / (locked + "_el")));
  for (const auto& p : {mapped, locked})
    for (const auto& f : {p, p + "_el", "sem." + p + "_mutex"})
      fs::remove(kShm / f);  // this test's own files, made above
}

TEST(ShmCleanCli, RefusesAnUnknownAction) {
  const auto r = testing::runCommand(testing::cliPath() + " shm purge", true);
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("expected 'clean'"), std::string::npos) << r.output;
}

}  // namespace
}  // namespace clearance

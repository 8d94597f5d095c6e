// Parameter parsing: lists, ranges, broadcasting, and error messages that name the parameter.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <poll.h>
#include <sys/stat.h>
#include <sys/sysmacros.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "multigrain/common/atomic_file.hpp"
#include "multigrain/common/params.hpp"

using namespace multigrain;

namespace {

std::vector<ParamSpec> specs() {
  return {positive("K", "1000", "density/time", "drag"),
          list(non_negative("rhod", "1", "density", "dust")),
          integer("n", "8", "count", 1, 100),
          choice("eos", "isothermal", {"isothermal", "adiabatic"}, "law")};
}

std::string error_of_list(const std::string& text, std::size_t max_values) {
  try {
    parse_number_list(text, "--x", max_values);
  } catch (const ParameterError& e) {
    return e.what();
  }
  return "";
}

std::string error_of(const std::map<std::string, std::string>& given) {
  try {
    ParamValues::parse(specs(), given);
  } catch (const ParameterError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(Params, DefaultsAndGiven) {
  const auto v = ParamValues::parse(specs(), {{"rhod", "0.5,0.25"}});
  EXPECT_EQ(v.number("K"), 1000.0);
  EXPECT_FALSE(v.was_given("K"));
  EXPECT_TRUE(v.was_given("rhod"));
  EXPECT_EQ(v.list("rhod"), (std::vector<double>{0.5, 0.25}));
  EXPECT_EQ(v.integer("n"), 8);
  EXPECT_EQ(v.choice("eos"), "isothermal");
}

TEST(Params, RangeList) {
  EXPECT_EQ(parse_number_list("0:1:5", "--x", 10), (std::vector<double>{0, 0.25, 0.5, 0.75, 1}));
  EXPECT_EQ(parse_number_list("3", "--x", 10), (std::vector<double>{3}));
  EXPECT_THROW(parse_number_list("0:1", "--x", 10), ParameterError);
  EXPECT_THROW(parse_number_list("0:1:2.5", "--x", 10), ParameterError);
  EXPECT_THROW(parse_number_list("1,,2", "--x", 10), ParameterError);
  // The limit is checked before expansion: a count of 1e15 would need 8 PB if expanded first.
  EXPECT_EQ(parse_number_list("0:1:10", "--x", 10).size(), 10u);
  EXPECT_NE(error_of_list("0:1:1e15", 10).find("holds 1000000000000000 values; at most 10"),
            std::string::npos);
  EXPECT_NE(error_of_list("1,2,3", 2).find("holds 3 values; at most 2"), std::string::npos);
  EXPECT_EQ(parse_number_list("1,2", "--x", 2).size(), 2u);
  // A list parameter holds at most 100 values (the species limit), whatever its spelling.
  EXPECT_NE(error_of({{"rhod", "0:1:101"}}).find("at most 100"), std::string::npos);
  EXPECT_EQ(error_of({{"rhod", "0:1:100"}}), "");
}

TEST(Params, ErrorsNameTheParameterAndRange) {
  EXPECT_NE(error_of({{"K", "-1"}}).find("--K"), std::string::npos);
  EXPECT_NE(error_of({{"K", "-1"}}).find("(0, inf)"), std::string::npos);
  EXPECT_NE(error_of({{"K", "nan"}}).find("--K"), std::string::npos);
  EXPECT_NE(error_of({{"K", "1e400"}}).find("--K"), std::string::npos);
  EXPECT_NE(error_of({{"n", "2.5"}}).find("integer"), std::string::npos);
  EXPECT_NE(error_of({{"n", "101"}}).find("[1, 100]"), std::string::npos);
  EXPECT_NE(error_of({{"eos", "polytropic"}}).find("adiabatic"), std::string::npos);
  EXPECT_NE(error_of({{"bogus", "1"}}).find("unknown parameter --bogus"), std::string::npos);
}

TEST(Params, SpeciesBroadcastAndMismatch) {
  std::vector<ParamSpec> s = {list(positive("K", "1", "", "")),
                              list(positive("rhod", "1", "", ""))};
  auto v = ParamValues::parse(s, {{"K", "1,2,3"}});
  EXPECT_EQ(species_count(v, {"K", "rhod"}), 3u);
  EXPECT_EQ(species_list(v, "rhod", 3), (std::vector<double>{1, 1, 1}));
  v = ParamValues::parse(s, {{"K", "1,2,3"}, {"rhod", "1,2"}});
  EXPECT_THROW(species_count(v, {"K", "rhod"}), ParameterError);
}

// Atomic writing replaces a regular file through a temporary and a rename, but writes a device
// or a pipe in place: renaming over /dev/null (as root) had replaced the device with a file.
TEST(AtomicFile, ReplacesRegularFilesAndWritesDevicesInPlace) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::path(::testing::TempDir()) / "atomic-file-test";
  fs::create_directories(dir);
  const fs::path file = dir / "out.json";
  multigrain::write_text_atomically(file, "first\n");
  multigrain::write_text_atomically(file, "second\n");
  std::ifstream in(file);
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line, "second");
  std::size_t left = 0;
  for (const auto& e : fs::directory_iterator(dir)) left += e.path() != file;
  EXPECT_EQ(left, 0u) << "a temporary file was left behind";
  const fs::path fifo = dir / "pipe";
  fs::remove(fifo);
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  // The read end is opened first without blocking, and read with a time-out: a build that
  // replaced the pipe by a file fails here in seconds instead of hanging until CTest's timeout.
  const int read_end = ::open(fifo.c_str(), O_RDONLY | O_NONBLOCK);
  ASSERT_GE(read_end, 0);
  multigrain::write_text_atomically(fifo, "through the pipe\n");
  pollfd ready{read_end, POLLIN, 0};
  std::string received;
  if (::poll(&ready, 1, 10000) > 0) {
    char buffer[64];
    const ssize_t got = ::read(read_end, buffer, sizeof buffer);
    if (got > 0) received.assign(buffer, static_cast<std::size_t>(got));
  }
  ::close(read_end);
  EXPECT_EQ(received, "through the pipe\n") << "nothing came through the pipe in 10 s";
  EXPECT_TRUE(fs::is_fifo(fifo)) << "the pipe was replaced by a file";
  // As root, a device node of our own (the null device's numbers) in the test's directory: a
  // wrong build that renames over it destroys that node, not the machine's /dev/null (one did).
  fs::path device = "/dev/null";
  if (::geteuid() == 0) {
    device = dir / "null";
    fs::remove(device);
    ASSERT_EQ(::mknod(device.c_str(), S_IFCHR | 0666, ::makedev(1, 3)), 0);
  }
  multigrain::write_text_atomically(device, "discarded\n");
  EXPECT_TRUE(fs::is_character_file(device)) << device << " was replaced by a file";
  fs::remove_all(dir);
}

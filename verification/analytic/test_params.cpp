// Parameter parsing: lists, ranges, broadcasting, and error messages that name the parameter.
#include <gtest/gtest.h>
#include <sys/stat.h>

#include <filesystem>
#include <fstream>
#include <thread>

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
  EXPECT_EQ(parse_number_list("0:1:5", "--x"), (std::vector<double>{0, 0.25, 0.5, 0.75, 1}));
  EXPECT_EQ(parse_number_list("3", "--x"), (std::vector<double>{3}));
  EXPECT_THROW(parse_number_list("0:1", "--x"), ParameterError);
  EXPECT_THROW(parse_number_list("0:1:2.5", "--x"), ParameterError);
  EXPECT_THROW(parse_number_list("1,,2", "--x"), ParameterError);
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
  std::thread reader([&] {
    std::ifstream pipe(fifo);
    std::getline(pipe, line);
  });
  multigrain::write_text_atomically(fifo, "through the pipe\n");
  reader.join();
  EXPECT_EQ(line, "through the pipe");
  EXPECT_TRUE(fs::is_fifo(fifo)) << "the pipe was replaced by a file";
  multigrain::write_text_atomically("/dev/null", "discarded\n");
  EXPECT_TRUE(fs::is_character_file("/dev/null"));
  fs::remove_all(dir);
}

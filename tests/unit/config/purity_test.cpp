// manager/core must stay pure C++ (DESIGN.md section 3): no Fast DDS, no
// threads, no clock reads, no sleeping. Time is passed in by the caller, so
// the same core runs live, in virtual time and in unit tests.
#include <gtest/gtest.h>

#include <unistd.h>

#include <array>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

namespace {

namespace fs = std::filesystem;

struct Forbidden {
  std::regex pattern;
  const char* why;
};

const std::array<Forbidden, 3> kForbidden{
    Forbidden{std::regex{R"(#\s*include\s*[<"](fastdds|fastrtps|fastcdr)/)"}, "includes Fast DDS"},
    Forbidden{std::regex{R"(std::(thread|jthread|async)\b|\bsleep_for\b|\bsleep_until\b)"},
              "starts a thread or sleeps"},
    Forbidden{std::regex{R"((system_clock|steady_clock)\s*::\s*now\b|high_resolution_clock)"}, "reads a clock"},
};

// Comments may name what is forbidden ("no std::thread here"); code may not.
std::string without_comments(const std::string& text) {
  static const std::regex block{R"(/\*[\s\S]*?\*/)"};
  static const std::regex line{R"(//[^\n]*)"};
  return std::regex_replace(std::regex_replace(text, block, " "), line, "");
}

bool is_source(const fs::path& p) {
  const auto ext = p.extension().string();
  return ext == ".cpp" || ext == ".hpp" || ext == ".h" || ext == ".cc" || ext == ".ipp";
}

// One line per offence: "<file>: <why>".
std::vector<std::string> offences_in(const fs::path& dir) {
  std::vector<std::string> offences;
  for (const auto& entry : fs::recursive_directory_iterator{dir}) {
    if (!entry.is_regular_file() || !is_source(entry.path())) continue;
    std::ifstream in{entry.path()};
    std::stringstream text;
    text << in.rdbuf();
    const std::string code = without_comments(text.str());
    for (const auto& f : kForbidden) {
      if (std::regex_search(code, f.pattern)) {
        offences.push_back(entry.path().string() + ": " + f.why);
      }
    }
  }
  return offences;
}

std::string joined(const std::vector<std::string>& lines) {
  std::string out;
  for (const auto& l : lines) out += l + "\n";
  return out;
}

TEST(CorePurity, ManagerCoreUsesNoMiddlewareThreadsOrClocks) {
  const fs::path core{MHM_CORE_DIR};
  ASSERT_TRUE(fs::is_directory(core / "include")) << core;
  const auto offences = offences_in(core);
  EXPECT_TRUE(offences.empty()) << joined(offences);
}

TEST(CorePurity, CoreLibraryLinksNoMiddleware) {
  std::ifstream in{fs::path{MHM_CORE_DIR} / "CMakeLists.txt"};
  ASSERT_TRUE(in) << "no manager/core/CMakeLists.txt";
  std::string line;
  while (std::getline(in, line)) {
    const auto code = line.substr(0, line.find('#'));
    EXPECT_FALSE(std::regex_search(code, std::regex{"fastrtps|fastdds|fastcdr|Threads::"}))
        << "manager/core/CMakeLists.txt: " << line;
  }
}

// The scanner itself: it must name the offending file and ignore comments.
class CorePurityScanner : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("mhm-purity-" + std::to_string(::getpid()));
    fs::create_directories(dir_ / "src");
  }
  void TearDown() override { fs::remove_all(dir_); }
  void write(const std::string& name, const std::string& text) { std::ofstream{dir_ / name} << text; }
  fs::path dir_;
};

TEST_F(CorePurityScanner, NamesEachOffendingFile) {
  write("src/clean.cpp", "// std::thread is not used here\n/* nor steady_clock::now() */\nint x;\n");
  write("src/dds.cpp", "#include <fastdds/dds/domain/DomainParticipant.hpp>\n");
  write("src/thread.hpp", "void f() { std::jthread t{[] {}}; }\n");
  write("src/clock.cpp", "auto t = std::chrono::steady_clock::now();\n");
  write("src/sleep.cpp", "void g() { std::this_thread::sleep_for(d); }\n");
  write("src/rtps.cpp", "#include \"fastrtps/attributes/ParticipantAttributes.h\"\n");
  const auto text = joined(offences_in(dir_));
  EXPECT_EQ(text.find("clean.cpp"), std::string::npos) << text;
  for (const char* bad : {"dds.cpp: includes Fast DDS", "thread.hpp: starts a thread", "clock.cpp: reads a clock",
                          "sleep.cpp: starts a thread or sleeps", "rtps.cpp: includes Fast DDS"}) {
    EXPECT_NE(text.find(bad), std::string::npos) << bad << " not in\n" << text;
  }
}

}  // namespace

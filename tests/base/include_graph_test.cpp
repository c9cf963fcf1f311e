// The include graph of hush's sources, read from the files: every `#include
// "..."` of the modules' .h and .cpp files (the modules are the folders the
// top CMakeLists.txt adds, but tests/ and bench/). A unit is a .h and the .cpp
// of the same stem (sim/world_file.h and sim/world_file.cpp are the unit
// sim/world_file); a module is a top folder. The house stands in layers when
//   - no unit includes, through other units, itself (a cycle of units);
//   - nothing includes X/internal/... from outside module X;
//   - no module includes, through other modules, itself.
// HUSH_INCLUDE_GRAPH_ROOT, when set, names another source tree to check (an
// older checkout, say) instead of this one.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <random>
#include <set>
#include <string>
#include <string_view>
#include <vector>

namespace hush {
namespace {

namespace fs = std::filesystem;

// One `#include "..."`: the including file and the included path, both
// relative to the source root.
struct Include {
  std::string from;
  std::string to;
};

struct IncludeGraph {
  std::vector<std::string> modules;  // top folders, in the order CMake adds them
  std::vector<std::string> files;    // every .h and .cpp of the modules
  std::vector<Include> includes;     // those that name a file of the source tree
};

// `text` without leading and trailing blanks.
std::string_view Trimmed(std::string_view text) {
  const size_t begin = text.find_first_not_of(" \t\r");
  if (begin == std::string_view::npos) return {};
  const size_t end = text.find_last_not_of(" \t\r");
  return text.substr(begin, end - begin + 1);
}

// The argument of every add_subdirectory(...) of the top CMakeLists.txt.
std::vector<std::string> AddedFolders(const fs::path& root) {
  std::ifstream in(root / "CMakeLists.txt");
  std::vector<std::string> folders;
  std::string line;
  constexpr std::string_view kCommand = "add_subdirectory(";
  while (std::getline(in, line)) {
    const std::string_view text = Trimmed(line);
    if (text.substr(0, kCommand.size()) != kCommand) continue;
    const size_t close = text.find(')');
    if (close == std::string_view::npos) continue;
    folders.emplace_back(Trimmed(text.substr(kCommand.size(), close - kCommand.size())));
  }
  return folders;
}

// The quoted paths of the `#include "..."` lines of `file`.
std::vector<std::string> QuotedIncludes(const fs::path& file) {
  std::ifstream in(file);
  std::vector<std::string> paths;
  std::string line;
  while (std::getline(in, line)) {
    std::string_view text = Trimmed(line);
    if (text.empty() || text.front() != '#') continue;
    text = Trimmed(text.substr(1));
    constexpr std::string_view kInclude = "include";
    if (text.substr(0, kInclude.size()) != kInclude) continue;
    text = Trimmed(text.substr(kInclude.size()));
    if (text.empty() || text.front() != '"') continue;
    const size_t close = text.find('"', 1);
    if (close == std::string_view::npos) continue;
    paths.emplace_back(text.substr(1, close - 1));
  }
  return paths;
}

// The graph of the sources under `root`.
IncludeGraph ReadIncludeGraph(const fs::path& root) {
  IncludeGraph graph;
  for (const std::string& folder : AddedFolders(root)) {
    if (folder != "tests" && folder != "bench") graph.modules.push_back(folder);
  }
  for (const std::string& module : graph.modules) {
    if (!fs::is_directory(root / module)) continue;
    for (const auto& entry : fs::recursive_directory_iterator(root / module)) {
      const std::string extension = entry.path().extension().string();
      if (!entry.is_regular_file() || (extension != ".h" && extension != ".cpp")) continue;
      graph.files.push_back(fs::relative(entry.path(), root).generic_string());
    }
  }
  std::sort(graph.files.begin(), graph.files.end());
  for (const std::string& file : graph.files) {
    for (const std::string& path : QuotedIncludes(root / file)) {
      if (fs::is_regular_file(root / path)) graph.includes.push_back({file, path});
    }
  }
  return graph;
}

// The unit of a file: its path without .h or .cpp.
std::string UnitOf(const std::string& file) {
  return fs::path(file).replace_extension().generic_string();
}

// The module of a file: its top folder.
std::string ModuleOf(const std::string& file) { return file.substr(0, file.find('/')); }

// A directed graph of names whose every edge keeps the include it stands for.
using Edges = std::map<std::string, std::map<std::string, Include>>;

// The cycles of `edges`, one per strongly connected component of more than
// one node (Tarjan), each as "a -> b -> a" with the include of every step.
std::vector<std::string> Cycles(const Edges& edges) {
  std::map<std::string, int> index, low;
  std::vector<std::string> stack;
  std::set<std::string> on_stack;
  std::vector<std::vector<std::string>> components;
  int next = 0;
  std::function<void(const std::string&)> visit = [&](const std::string& node) {
    index[node] = low[node] = next++;
    stack.push_back(node);
    on_stack.insert(node);
    if (const auto out = edges.find(node); out != edges.end()) {
      for (const auto& [target, include] : out->second) {
        if (!index.count(target)) {
          visit(target);
          low[node] = std::min(low[node], low[target]);
        } else if (on_stack.count(target)) {
          low[node] = std::min(low[node], index[target]);
        }
      }
    }
    if (low[node] != index[node]) return;
    std::vector<std::string> component;
    std::string member;
    do {
      member = stack.back();
      stack.pop_back();
      on_stack.erase(member);
      component.push_back(member);
    } while (member != node);
    if (component.size() > 1) components.push_back(component);
  };
  for (const auto& [node, out] : edges) {
    if (!index.count(node)) visit(node);
  }

  // In each component, the shortest way from its first node back to itself.
  std::vector<std::string> cycles;
  for (const auto& component : components) {
    const std::set<std::string> members(component.begin(), component.end());
    const std::string& start = *members.begin();
    std::map<std::string, std::string> parent;
    std::vector<std::string> frontier = {start};
    std::string last;
    while (last.empty() && !frontier.empty()) {
      std::vector<std::string> following;
      for (const std::string& node : frontier) {
        for (const auto& [target, include] : edges.at(node)) {
          if (!members.count(target) || parent.count(target)) continue;
          parent[target] = node;
          if (target == start) {
            last = node;
            break;
          }
          following.push_back(target);
        }
        if (!last.empty()) break;
      }
      frontier = following;
    }
    std::vector<std::string> path = {start};
    for (std::string node = last; node != start; node = parent.at(node)) path.push_back(node);
    path.push_back(start);
    std::reverse(path.begin() + 1, path.end() - 1);
    std::string text = path.front();
    for (size_t k = 0; k + 1 < path.size(); ++k) {
      const Include& include = edges.at(path[k]).at(path[k + 1]);
      text += " -> " + path[k + 1] + " (" + include.from + " includes " + include.to + ")";
    }
    cycles.push_back(text);
  }
  return cycles;
}

// (a) Cycles of units.
std::vector<std::string> UnitCycles(const IncludeGraph& graph) {
  Edges edges;
  for (const Include& include : graph.includes) {
    const std::string from = UnitOf(include.from), to = UnitOf(include.to);
    if (from != to) edges[from].emplace(to, include);
    edges[to];
  }
  return Cycles(edges);
}

// (b) Includes of X/internal/... from outside module X.
std::vector<std::string> ForeignInternalIncludes(const IncludeGraph& graph) {
  std::vector<std::string> found;
  for (const Include& include : graph.includes) {
    const std::string owner = ModuleOf(include.to);
    const bool internal = include.to.find("/internal/") != std::string::npos;
    if (internal && ModuleOf(include.from) != owner) {
      found.push_back(include.from + " includes " + include.to + ", internal to " + owner + "/");
    }
  }
  return found;
}

// (c) Cycles of modules.
std::vector<std::string> ModuleCycles(const IncludeGraph& graph) {
  Edges edges;
  for (const Include& include : graph.includes) {
    const std::string from = ModuleOf(include.from), to = ModuleOf(include.to);
    if (from != to) edges[from].emplace(to, include);
    edges[to];
  }
  return Cycles(edges);
}

std::string Lines(const std::vector<std::string>& items) {
  std::string text;
  for (const std::string& item : items) text += "  " + item + "\n";
  return text;
}

fs::path SourceRoot() {
  const char* other = std::getenv("HUSH_INCLUDE_GRAPH_ROOT");
  return other && *other ? fs::path(other) : fs::path(HUSH_SOURCE_DIR);
}

class HushIncludeGraph : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { graph_ = new IncludeGraph(ReadIncludeGraph(SourceRoot())); }
  static void TearDownTestSuite() {
    delete graph_;
    graph_ = nullptr;
  }
  static const IncludeGraph& graph() { return *graph_; }

 private:
  static IncludeGraph* graph_;
};
IncludeGraph* HushIncludeGraph::graph_ = nullptr;

// The checks below see the whole house, not an empty tree.
TEST_F(HushIncludeGraph, ReadsEveryModule) {
  const std::vector<std::string>& modules = graph().modules;
  for (const char* module : {"base", "planning", "sim", "abstraction", "api", "render", "app"}) {
    EXPECT_NE(std::find(modules.begin(), modules.end(), module), modules.end()) << module;
  }
  EXPECT_GT(graph().files.size(), 100u);
  EXPECT_GT(graph().includes.size(), 300u);
}

TEST_F(HushIncludeGraph, HasNoCycleOfUnits) {
  const std::vector<std::string> cycles = UnitCycles(graph());
  EXPECT_TRUE(cycles.empty()) << "include cycles of units (a .h and its .cpp):\n" << Lines(cycles);
}

TEST_F(HushIncludeGraph, IncludesNoOtherModulesInternalHeaders) {
  const std::vector<std::string> found = ForeignInternalIncludes(graph());
  EXPECT_TRUE(found.empty()) << "internal headers included from another module:\n" << Lines(found);
}

TEST_F(HushIncludeGraph, HasNoCycleOfModules) {
  const std::vector<std::string> cycles = ModuleCycles(graph());
  EXPECT_TRUE(cycles.empty()) << "include cycles of modules:\n" << Lines(cycles);
}

// A tree of a few files, written under the system temp dir and removed after.
class SmallTree {
 public:
  SmallTree() {
    root_ = fs::temp_directory_path() /
            ("hush_include_graph_" + std::to_string(std::random_device{}()));
    fs::create_directories(root_);
    Write("CMakeLists.txt",
          "add_subdirectory(low)\nadd_subdirectory(high)\n"
          "add_subdirectory(tests)\n");
  }
  ~SmallTree() { fs::remove_all(root_); }
  void Write(const std::string& file, const std::string& text) {
    fs::create_directories((root_ / file).parent_path());
    std::ofstream(root_ / file) << text;
  }
  const fs::path& root() const { return root_; }

 private:
  fs::path root_;
};

// Each check fails where it should, on a tree made to fail it.
TEST(IncludeGraphChecks, FindACycleThroughTheCppOfAUnit) {
  SmallTree tree;
  tree.Write("low/a.h", "#pragma once\n");
  tree.Write("low/a.cpp", "#include \"low/a.h\"\n#include \"low/b.h\"\n");
  tree.Write("low/b.h", "#pragma once\n  #  include \"low/a.h\"  // a comment\n");
  tree.Write("low/c.h", "#include <low/b.h>\n#include \"low/missing.h\"\n");
  const std::vector<std::string> cycles = UnitCycles(ReadIncludeGraph(tree.root()));
  ASSERT_EQ(cycles.size(), 1u) << Lines(cycles);
  EXPECT_EQ(cycles[0],
            "low/a -> low/b (low/a.cpp includes low/b.h) -> low/a (low/b.h includes low/a.h)");
}

TEST(IncludeGraphChecks, FindAnotherModulesInternalHeader) {
  SmallTree tree;
  tree.Write("low/internal/detail.h", "#pragma once\n");
  tree.Write("low/a.cpp", "#include \"low/internal/detail.h\"\n");
  tree.Write("high/b.cpp", "#include \"low/internal/detail.h\"\n");
  tree.Write("tests/low/detail_test.cpp", "#include \"low/internal/detail.h\"\n");
  const std::vector<std::string> found = ForeignInternalIncludes(ReadIncludeGraph(tree.root()));
  ASSERT_EQ(found.size(), 1u) << Lines(found);
  EXPECT_EQ(found[0], "high/b.cpp includes low/internal/detail.h, internal to low/");
}

TEST(IncludeGraphChecks, FindACycleOfModules) {
  SmallTree tree;
  tree.Write("low/a.h", "#pragma once\n");
  tree.Write("low/b.cpp", "#include \"high/c.h\"\n");
  tree.Write("high/c.h", "#include \"low/a.h\"\n");
  const IncludeGraph graph = ReadIncludeGraph(tree.root());
  EXPECT_TRUE(UnitCycles(graph).empty());
  const std::vector<std::string> cycles = ModuleCycles(graph);
  ASSERT_EQ(cycles.size(), 1u) << Lines(cycles);
  EXPECT_EQ(cycles[0],
            "high -> low (high/c.h includes low/a.h) -> high (low/b.cpp includes high/c.h)");
}

}  // namespace
}  // namespace hush

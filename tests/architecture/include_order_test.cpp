// The include graph between src/ folders follows one direction: a folder includes only itself and folders below it.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <regex>
#include <string>
#include <vector>

namespace {

// The allowed order, bottom first (also in README.md, "Layout"): a file in folder i may include folders 0..i.
// core holds the value types every layer shares and includes nothing above it; cli is the top.
const std::vector<std::string> kFolderOrder = {"core", "cl", "io", "analysis", "tf", "image", "render", "search",
                                                "dist", "api", "serve", "cli"};

struct IncludeEdge {
    std::string file;    // src-relative path of the including file
    std::string folder;  // its folder
    std::string target;  // the folder of the included header
};

int rank_of(const std::string& folder) {
    const auto it = std::find(kFolderOrder.begin(), kFolderOrder.end(), folder);
    return it == kFolderOrder.end() ? -1 : static_cast<int>(it - kFolderOrder.begin());
}

// Every `#include "folder/...` line of `text` as an edge from `folder`.
std::vector<IncludeEdge> edges_of(const std::string& file, const std::string& folder, const std::string& text) {
    static const std::regex include(R"(^\s*#\s*include\s*"([A-Za-z0-9_]+)/[^"]*")");
    std::vector<IncludeEdge> out;
    std::size_t start = 0;
    while (start <= text.size()) {
        const std::size_t end = std::min(text.find('\n', start), text.size());
        const std::string line = text.substr(start, end - start);
        std::smatch m;
        if (std::regex_search(line, m, include)) out.push_back({file, folder, m[1].str()});
        start = end + 1;
    }
    return out;
}

// The edges that go against the order (or touch a folder the order does not list), as readable lines.
std::vector<std::string> violations(const std::vector<IncludeEdge>& edges) {
    std::vector<std::string> out;
    for (const IncludeEdge& e : edges) {
        const int from = rank_of(e.folder), to = rank_of(e.target);
        if (from < 0) out.push_back(e.file + ": folder '" + e.folder + "' is not in the layer order");
        else if (to < 0) out.push_back(e.file + ": includes folder '" + e.target + "', which is not in the layer order");
        else if (to > from) out.push_back(e.file + ": " + e.folder + " includes " + e.target + ", a layer above it");
    }
    return out;
}

std::vector<IncludeEdge> project_edges() {
    const std::filesystem::path src = std::filesystem::path(VISHIST_PROJECT_DIR) / "src";
    std::vector<IncludeEdge> edges;
    for (const auto& entry : std::filesystem::recursive_directory_iterator(src)) {
        if (!entry.is_regular_file()) continue;
        const std::string ext = entry.path().extension().string();
        if (ext != ".cpp" && ext != ".hpp" && ext != ".h") continue;
        const std::filesystem::path rel = std::filesystem::relative(entry.path(), src);
        std::ifstream in(entry.path(), std::ios::binary);
        const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
        for (IncludeEdge& e : edges_of(rel.string(), rel.begin()->string(), text)) edges.push_back(std::move(e));
    }
    return edges;
}

TEST(IncludeOrder, EverySrcFolderIncludesOnlyItselfAndLowerLayers) {
    const std::vector<IncludeEdge> edges = project_edges();
    ASSERT_GT(edges.size(), 100u) << "the scan found too few #include lines under src/";
    std::string report;
    for (const std::string& v : violations(edges)) report += v + "\n";
    EXPECT_TRUE(report.empty()) << report;
}

TEST(IncludeOrder, CoreIncludesNoOtherFolder) {
    for (const IncludeEdge& e : project_edges())
        if (e.folder == "core") EXPECT_EQ(e.target, "core") << e.file;
}

TEST(IncludeOrder, EveryFolderOfSrcIsPlacedInTheOrder) {
    const std::filesystem::path src = std::filesystem::path(VISHIST_PROJECT_DIR) / "src";
    for (const auto& entry : std::filesystem::directory_iterator(src))
        if (entry.is_directory()) EXPECT_GE(rank_of(entry.path().filename().string()), 0) << entry.path();
}

// The check itself: an edge upward (a cycle once the downward edge exists) is reported, one downward is not.
TEST(IncludeOrder, AnUpwardIncludeIsReported) {
    const auto down = edges_of("render/x.cpp", "render", "#include \"core/volume.hpp\"\n#include <vector>\n");
    ASSERT_EQ(down.size(), 1u);
    EXPECT_TRUE(violations(down).empty());
    const auto up = edges_of("io/y.hpp", "io", "// text\n  #  include \"render/view_geometry.hpp\"\n");
    ASSERT_EQ(up.size(), 1u);
    const auto found = violations(up);
    ASSERT_EQ(found.size(), 1u);
    EXPECT_NE(found[0].find("io includes render"), std::string::npos) << found[0];
    const auto unknown = edges_of("core/z.hpp", "core", "#include \"newfolder/a.hpp\"\n");
    EXPECT_EQ(violations(unknown).size(), 1u);
}

}  // namespace

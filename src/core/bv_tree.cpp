// Stage 2: the bounding-volume tree (Kanaya et al. 2.1). A node's vertices are split by planes
// through their centroid: one plane for an axis plan or the longest-axis plan, three at once for
// an octree. The plane normals are world axes for an AABB tree and the node's own box axes for an
// OBB tree. A vertex on a plane goes to the negative side. Every child box is refitted to its
// vertices with the same box type; empty children are dropped and nodes with fewer than two
// vertices stay leaves. Only index lists are copied per node, never coordinates.
#include "core/bv_tree.h"

#include <array>
#include <sstream>

#include "core/errors.h"

namespace autocage {

namespace {

constexpr int kMaxDepth = 8;
constexpr int kMaxAxisLevels = 12;

[[noreturn]] void bad_plan(const std::string& text) {
  throw OptionError(
      "split plan \"" + text + "\": expected a comma-separated list of x, y, z (1 to " +
      std::to_string(kMaxAxisLevels) + " levels, e.g. \"y,y,x,x\"), \"octree:D\" or " +
      "\"longest:D\" with D in 1.." + std::to_string(kMaxDepth));
}

std::string trim(const std::string& s) {
  size_t b = s.find_first_not_of(" \t");
  if (b == std::string::npos) return "";
  size_t e = s.find_last_not_of(" \t");
  return s.substr(b, e - b + 1);
}

int parse_depth(const std::string& digits, const std::string& text) {
  if (digits.empty() || digits.size() > 2) bad_plan(text);
  for (char c : digits) {
    if (c < '0' || c > '9') bad_plan(text);
  }
  int d = std::stoi(digits);
  if (d < 1 || d > kMaxDepth) bad_plan(text);
  return d;
}

}  // namespace

SplitPlan SplitPlan::parse(const std::string& text) {
  const std::string s = trim(text);
  SplitPlan plan;
  for (auto [prefix, kind] : {std::pair<const char*, Kind>{"octree:", Kind::Octree},
                              std::pair<const char*, Kind>{"longest:", Kind::Longest}}) {
    const std::string p = prefix;
    if (s.compare(0, p.size(), p) == 0) {
      plan.kind = kind;
      plan.axes.clear();
      plan.depth = parse_depth(trim(s.substr(p.size())), text);
      return plan;
    }
  }
  plan.kind = Kind::Axes;
  plan.axes.clear();
  std::stringstream in(s);
  std::string token;
  while (std::getline(in, token, ',')) {
    token = trim(token);
    if (token.size() != 1 || token[0] < 'x' || token[0] > 'z') bad_plan(text);
    plan.axes.push_back(token[0] - 'x');
  }
  if (s.empty() || s.back() == ',' || plan.axes.empty() ||
      static_cast<int>(plan.axes.size()) > kMaxAxisLevels) {
    bad_plan(text);
  }
  plan.depth = static_cast<int>(plan.axes.size());
  return plan;
}

std::string SplitPlan::str() const {
  switch (kind) {
    case Kind::Octree:
      return "octree:" + std::to_string(depth);
    case Kind::Longest:
      return "longest:" + std::to_string(depth);
    case Kind::Axes:
      break;
  }
  std::string s;
  for (size_t i = 0; i < axes.size(); ++i) {
    if (i) s += ',';
    s += static_cast<char>('x' + axes[i]);
  }
  return s;
}

namespace {

struct TreeBuilder {
  const std::vector<Vec3>& points;
  BvType type;
  const SplitPlan& plan;
  BvTree tree;
  std::vector<unsigned char> codes;  // side codes of the node being split, reused

  // The plane normals that split `node` at its depth (1 or 3 of them).
  std::vector<Vec3> split_normals(const BvNode& node) const {
    const Mat3& axes = node.box.axes;  // identity for an AABB
    switch (plan.kind) {
      case SplitPlan::Kind::Octree:
        return {axes.col(0), axes.col(1), axes.col(2)};
      case SplitPlan::Kind::Longest: {
        Eigen::Index k;
        node.box.half.maxCoeff(&k);  // first of equal extents
        return {axes.col(k)};
      }
      case SplitPlan::Kind::Axes:
        break;
    }
    return {axes.col(plan.axes[node.depth])};
  }

  // Builds the subtree of nodes[index] in depth-first order.
  void split(int index) {
    const int depth = tree.nodes[index].depth;
    if (depth >= plan.levels() || tree.nodes[index].vertices.size() < 2) {
      tree.leaves.push_back(index);
      return;
    }
    const std::vector<Vec3> normals = split_normals(tree.nodes[index]);
    const std::vector<int>& verts = tree.nodes[index].vertices;  // not used once nodes grow
    Vec3 centroid = Vec3::Zero();
    for (int v : verts) centroid += points[v];
    centroid /= static_cast<double>(verts.size());
    // Counting sort by side code: one exact allocation per child, none for empty ones.
    const size_t n = verts.size();
    codes.resize(n);
    std::array<size_t, 8> count{};
    for (size_t i = 0; i < n; ++i) {
      const Vec3 d = points[verts[i]] - centroid;
      unsigned code = 0;
      for (size_t k = 0; k < normals.size(); ++k) code |= unsigned(d.dot(normals[k]) > 0) << k;
      codes[i] = static_cast<unsigned char>(code);
      ++count[code];
    }
    std::vector<std::vector<int>> parts(size_t(1) << normals.size());
    for (size_t c = 0; c < parts.size(); ++c) parts[c].reserve(count[c]);
    for (size_t i = 0; i < n; ++i) parts[codes[i]].push_back(verts[i]);
    // The parent's list is kept (nodes own their vertices); children take the parts.
    for (auto& part : parts) {
      if (part.empty()) continue;
      BvNode child;
      child.box = fit_box(points, part, type);
      child.depth = depth + 1;
      child.parent = index;
      child.vertices = std::move(part);
      const int c = static_cast<int>(tree.nodes.size());
      tree.nodes.push_back(std::move(child));
      tree.nodes[index].children.push_back(c);
      split(c);
    }
  }
};

}  // namespace

BvTree build_bv_tree(const std::vector<Vec3>& points, const BvOptions& bv,
                     const BvTreeOptions& options) {
  TreeBuilder builder{points, bv.type, options.split, {}, {}};
  BvNode root;
  root.box = fit_box(points, {}, bv.type);
  root.vertices.resize(points.size());
  for (size_t i = 0; i < points.size(); ++i) root.vertices[i] = static_cast<int>(i);
  builder.tree.nodes.push_back(std::move(root));
  builder.split(0);
  return std::move(builder.tree);
}

}  // namespace autocage

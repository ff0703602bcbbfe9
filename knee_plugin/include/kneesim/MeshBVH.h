#pragma once
// MeshBVH: a bounding-volume hierarchy (axis-aligned box tree) over a fixed set
// of points (for the contact model: triangle centroids in the mesh body frame),
// built once, queried many times with an oriented box without allocating.
//
// Build: top-down median split along the longest extent of the node's points
// until a node holds at most maxLeafSize points, so the tree is balanced
// (depth <= log2(n / maxLeafSize) + 2). Nodes are stored depth-first (left
// child = node + 1), and the points are permuted into "tree order": every node
// covers one contiguous range [begin, begin + count) of getOrder(). A
// depth-first traversal that visits left before right therefore reports leaf
// ranges in increasing order, so code that walks all leaves touched by a query
// visits points in the same order as a plain loop over tree order.
//
// Query: conservative overlap of node boxes with an oriented box by the
// separating-axis test on the 6 face axes (edge-edge axes are skipped: a few
// false positives, never a false negative). Callers do the exact per-point test.
#include <SimTKcommon.h>

#include <vector>

namespace kneesim {

/// Oriented box in the points' frame: centre, axes (columns of R, orthonormal)
/// and half extents along those axes.
struct OrientedBox {
    SimTK::Vec3 center{0};
    SimTK::Rotation R;        ///< columns = box axes expressed in the points' frame
    SimTK::Vec3 halfExtents{0};
};

class MeshBVH {
public:
    struct Node {
        SimTK::Vec3 lo, hi;  ///< bounds of the node's points
        int begin = 0;       ///< first point (tree order)
        int count = 0;       ///< number of points
        int right = -1;      ///< index of the right child; -1 for a leaf (left child = this + 1)
    };

    static constexpr int kMaxDepth = 64;

    MeshBVH() = default;
    explicit MeshBVH(const std::vector<SimTK::Vec3>& points, int maxLeafSize = 8) {
        build(points, maxLeafSize);
    }
    void build(const std::vector<SimTK::Vec3>& points, int maxLeafSize = 8);

    int getNumPoints() const { return static_cast<int>(order_.size()); }
    int getNumNodes() const { return static_cast<int>(nodes_.size()); }
    int getDepth() const { return depth_; }
    const std::vector<Node>& getNodes() const { return nodes_; }
    /// order[k] = original index of the k-th point in tree order.
    const std::vector<int>& getOrder() const { return order_; }

    /// Conservative AABB-vs-oriented-box overlap (separating axes: 3 + 3 faces).
    static bool overlaps(const SimTK::Vec3& lo, const SimTK::Vec3& hi, const OrientedBox& box);

    /// Call visit(begin, end) for every leaf whose box may overlap `box`, in
    /// increasing tree order; [begin, end) indexes tree order. No allocation.
    template <class Visit>
    void forEachLeafOverlapping(const OrientedBox& box, Visit&& visit) const {
        if (nodes_.empty()) return;
        int stack[kMaxDepth + 2];
        int top = 0;
        stack[top++] = 0;
        while (top > 0) {
            const Node& nd = nodes_[stack[--top]];
            if (!overlaps(nd.lo, nd.hi, box)) continue;
            if (nd.right < 0) { visit(nd.begin, nd.begin + nd.count); continue; }
            const int self = static_cast<int>(&nd - nodes_.data());
            stack[top++] = nd.right;  // pushed first: popped after the left subtree
            stack[top++] = self + 1;
        }
    }

    /// Original indices of the points inside `box` (exact test with a relative
    /// tolerance of 1e-12 on the extents), in tree order. Allocates: for tests
    /// and tools, not for the force loop.
    void findPointsInBox(const std::vector<SimTK::Vec3>& points, const OrientedBox& box,
                         std::vector<int>& originalIndices) const;

private:
    int buildNode(const std::vector<SimTK::Vec3>& pts, int begin, int count, int depth);
    std::vector<Node> nodes_;
    std::vector<int> order_;
    int maxLeaf_ = 8;
    int depth_ = 0;
};

}  // namespace kneesim

#include "quadric_collapse.h"

#include <Eigen/Geometry>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <utility>
#include <vector>

namespace lapdeform::detail {

namespace {

// A symmetric 4 × 4 matrix A, the sum of plane quadrics, as its upper triangle; A(x) is the
// squared distance form [x; 1]ᵀ A [x; 1].
struct Quadric
{
    std::array<double, 10> a{};  // aa ab ac ad bb bc bd cc cd dd

    static Quadric plane(const Vec3& n, double d, double weight)
    {
        Quadric q;
        q.a = {n.x() * n.x(), n.x() * n.y(), n.x() * n.z(), n.x() * d, n.y() * n.y(),
               n.y() * n.z(), n.y() * d,     n.z() * n.z(), n.z() * d, d * d};
        for (double& c : q.a)
            c *= weight;
        return q;
    }

    Quadric& operator+=(const Quadric& other)
    {
        for (std::size_t k = 0; k < a.size(); ++k)
            a[k] += other.a[k];
        return *this;
    }

    double operator()(const Vec3& x) const
    {
        const double u = x.x(), v = x.y(), w = x.z();
        return a[0] * u * u + 2 * a[1] * u * v + 2 * a[2] * u * w + 2 * a[3] * u + a[4] * v * v +
               2 * a[5] * v * w + 2 * a[6] * v + a[7] * w * w + 2 * a[8] * w + a[9];
    }
};

// The reciprocal of a triangle's aspect ratio (longest edge over its height): 0 when degenerate,
// 2/√3 when equilateral.
double inverse_aspect(const Vec3& p0, const Vec3& p1, const Vec3& p2)
{
    const double longest = std::max({(p0 - p1).squaredNorm(), (p1 - p2).squaredNorm(), (p2 - p0).squaredNorm()});
    return longest > 0.0 ? (p1 - p0).cross(p2 - p0).norm() / longest : 0.0;
}

// The vertices' queued collapses, cheapest first and, at equal cost, the lower vertex first: a
// binary heap of vertices holding each at most once, so that queuing a vertex again moves its
// one collapse in place instead of leaving a stale entry behind.
class CollapseQueue
{
  public:
    explicit CollapseQueue(std::size_t vertices) : at_(vertices, kAbsent), cost_(vertices), to_(vertices) {}

    bool empty() const { return heap_.empty(); }
    int top() const { return heap_.front(); }
    int target(int v) const { return to_[v]; }

    // Queues v's collapse into `to` at `cost`, replacing the one v had.
    void put(int v, double cost, int to)
    {
        cost_[v] = cost;
        to_[v] = to;
        if (at_[v] == kAbsent)
        {
            at_[v] = heap_.size();
            heap_.push_back(v);
        }
        up(at_[v]);
        down(at_[v]);
    }

    // Takes v's collapse out of the queue, if it has one.
    void remove(int v)
    {
        const std::size_t i = at_[v];
        if (i == kAbsent)
            return;
        at_[v] = kAbsent;
        const int last = heap_.back();
        heap_.pop_back();
        if (i == heap_.size())
            return;
        heap_[i] = last;
        at_[last] = i;
        up(i);
        down(at_[last]);
    }

  private:
    static constexpr std::size_t kAbsent = static_cast<std::size_t>(-1);

    bool before(int a, int b) const { return cost_[a] != cost_[b] ? cost_[a] < cost_[b] : a < b; }

    void place(std::size_t i, int v)
    {
        heap_[i] = v;
        at_[v] = i;
    }

    void up(std::size_t i)
    {
        const int v = heap_[i];
        for (; i > 0 && before(v, heap_[(i - 1) / 2]); i = (i - 1) / 2)
            place(i, heap_[(i - 1) / 2]);
        place(i, v);
    }

    void down(std::size_t i)
    {
        const int v = heap_[i];
        for (;;)
        {
            std::size_t child = 2 * i + 1;
            if (child >= heap_.size())
                break;
            if (child + 1 < heap_.size() && before(heap_[child + 1], heap_[child]))
                ++child;
            if (!before(heap_[child], v))
                break;
            place(i, heap_[child]);
            i = child;
        }
        place(i, v);
    }

    std::vector<int> heap_;
    std::vector<std::size_t> at_;  // each vertex's place in heap_, or kAbsent
    std::vector<double> cost_;
    std::vector<int> to_;
};

class Simplifier
{
  public:
    Simplifier(const Positions& p, const std::vector<Triangle>& triangles, const CollapseLimits& limits)
        : limits_(limits), points_(static_cast<std::size_t>(p.rows())), triangles_(triangles),
          face_alive_(triangles.size(), 1), faces_(points_.size()), quadrics_(points_.size()),
          boundary_(points_.size(), 0), removed_(points_.size(), 0), alive_(static_cast<int>(points_.size())),
          queue_(points_.size()), mark_(points_.size(), 0)
    {
        for (std::size_t v = 0; v < points_.size(); ++v)
            points_[v] = p.row(static_cast<Eigen::Index>(v)).transpose();
        std::vector<std::array<int, 2>> edges;
        for (std::size_t f = 0; f < triangles_.size(); ++f)
        {
            const Triangle& t = triangles_[f];
            const Vec3 n = (points_[t[1]] - points_[t[0]]).cross(points_[t[2]] - points_[t[0]]);
            const double twice_area = n.norm();
            if (twice_area > 0.0)
            {
                const Vec3 unit = n / twice_area;
                const Quadric q = Quadric::plane(unit, -unit.dot(points_[t[0]]), 0.5 * twice_area);
                for (int v : t)
                    quadrics_[v] += q;
            }
            for (int k = 0; k < 3; ++k)
            {
                faces_[t[k]].push_back(static_cast<int>(f));
                const auto [lo, hi] = std::minmax(t[k], t[(k + 1) % 3]);
                edges.push_back({lo, hi});
            }
        }
        // An edge of one face lies on the boundary.
        std::sort(edges.begin(), edges.end());
        for (std::size_t k = 0; k < edges.size();)
        {
            std::size_t end = k;
            while (end < edges.size() && edges[end] == edges[k])
                ++end;
            if (end - k == 1)
                boundary_[edges[k][0]] = boundary_[edges[k][1]] = 1;
            k = end;
        }
    }

    void run(int vertices)
    {
        for (int v = 0; v < static_cast<int>(points_.size()); ++v)
            enqueue(v, false);
        while (alive_ > vertices && !queue_.empty())
        {
            const int v = queue_.top(), w = queue_.target(v);
            queue_.remove(v);
            if (!allowed(v, w))
            {
                enqueue(v, true);
                continue;
            }
            collapse(v, w);
        }
    }

    Collapsed result() const
    {
        Collapsed out;
        std::vector<int> index(points_.size(), -1);
        for (std::size_t v = 0; v < points_.size(); ++v)
            if (!removed_[v])
            {
                index[v] = static_cast<int>(out.kept.size());
                out.kept.push_back(static_cast<int>(v));
            }
        for (std::size_t f = 0; f < triangles_.size(); ++f)
            if (face_alive_[f])
            {
                const Triangle& t = triangles_[f];
                out.triangles.push_back({index[t[0]], index[t[1]], index[t[2]]});
            }
        return out;
    }

  private:
    // Queues v's cheapest collapse; with `checked`, its cheapest allowed one. A vertex without
    // one waits until a collapse next to it chooses again. Whether a collapse is allowed is
    // asked when it comes out of the queue (the question is the costly part), and a refused
    // vertex is queued again, checked: its unchecked candidate is no dearer than the allowed
    // one, so it never comes out later than that one would.
    void enqueue(int v, bool checked)
    {
        queue_.remove(v);
        if (boundary_[v] || faces_[v].empty())
            return;
        // An interior vertex's neighbours are the corners that follow it in its faces, each once.
        const double longest = limits_.max_edge_length * limits_.max_edge_length;
        choices_.clear();
        for (int f : faces_[v])
        {
            const Triangle& t = triangles_[f];
            const int w = t[0] == v ? t[1] : t[1] == v ? t[2] : t[0];
            if ((points_[v] - points_[w]).squaredNorm() <= longest)
                choices_.emplace_back(quadrics_[v](points_[w]) + quadrics_[w](points_[w]), w);
        }
        if (!checked)
        {
            const auto cheapest = std::min_element(choices_.begin(), choices_.end());
            if (cheapest != choices_.end())
                queue_.put(v, cheapest->first, cheapest->second);
            return;
        }
        std::sort(choices_.begin(), choices_.end());
        for (const auto& [cost, w] : choices_)
            if (allowed(v, w))
            {
                queue_.put(v, cost, w);
                return;
            }
    }

    // Whether v may collapse into its neighbour w.
    bool allowed(int v, int w)
    {
        // The two faces on the edge, and the vertices opposite it.
        int opposite[2], found = 0;
        for (int f : faces_[v])
        {
            const Triangle& t = triangles_[f];
            if (t[0] != w && t[1] != w && t[2] != w)
                continue;
            if (found == 2)
                return false;
            opposite[found++] = t[0] != v && t[0] != w ? t[0] : t[1] != v && t[1] != w ? t[1] : t[2];
        }
        if (found != 2 || opposite[0] == opposite[1])
            return false;
        // The link condition: v and w have no common neighbour but the two opposite vertices,
        // which keep three neighbours at least (a vertex has as many as faces, one more on the
        // boundary).
        for (int o : opposite)
            if (faces_[o].size() + boundary_[o] <= 3)
                return false;
        ++token_;
        for (int f : faces_[v])
            for (int u : triangles_[f])
                mark_[u] = token_;
        for (int f : faces_[w])
            for (int u : triangles_[f])
                if (mark_[u] == token_ && u != v && u != w && u != opposite[0] && u != opposite[1])
                    return false;
        // The faces that stay: none turned by 90° or more, none degenerate, and the worst aspect
        // ratio no worse than before unless it stays within the limit.
        double before = std::numeric_limits<double>::infinity(), after = before;
        for (int f : faces_[v])
        {
            const Triangle& t = triangles_[f];
            const Vec3 &a = points_[t[0]], &b = points_[t[1]], &c = points_[t[2]];
            before = std::min(before, inverse_aspect(a, b, c));
            if (t[0] == w || t[1] == w || t[2] == w)
                continue;
            const Vec3& x = points_[w];
            const Vec3 &a1 = t[0] == v ? x : a, &b1 = t[1] == v ? x : b, &c1 = t[2] == v ? x : c;
            const Vec3 n0 = (b - a).cross(c - a), n1 = (b1 - a1).cross(c1 - a1);
            if (!(n0.dot(n1) > 0.0))
                return false;
            after = std::min(after, inverse_aspect(a1, b1, c1));
        }
        return after > before || after > 1.0 / limits_.max_aspect_ratio;
    }

    void collapse(int v, int w)
    {
        for (int f : faces_[v])
        {
            Triangle& t = triangles_[f];
            if (t[0] == w || t[1] == w || t[2] == w)
            {
                face_alive_[f] = 0;
                for (int u : t)
                    if (u != v)
                    {
                        auto& list = faces_[u];
                        list.erase(std::find(list.begin(), list.end(), f));
                    }
                continue;
            }
            for (int& u : t)
                if (u == v)
                    u = w;
            faces_[w].push_back(f);
        }
        faces_[v].clear();
        faces_[v].shrink_to_fit();
        removed_[v] = 1;
        quadrics_[w] += quadrics_[v];
        --alive_;
        // w and the vertices around it choose again (in any order: the queue's is by cost).
        enqueue(w, false);
        ++token_;
        for (int f : faces_[w])
            for (int u : triangles_[f])
                if (u != w && mark_[u] != token_)
                {
                    mark_[u] = token_;
                    enqueue(u, false);
                }
    }

    CollapseLimits limits_;
    std::vector<Vec3> points_;
    std::vector<Triangle> triangles_;
    std::vector<char> face_alive_;
    std::vector<std::vector<int>> faces_;  // of each vertex
    std::vector<Quadric> quadrics_;
    std::vector<char> boundary_;
    std::vector<char> removed_;  // collapsed into a neighbour
    int alive_;
    CollapseQueue queue_;
    // Scratch, kept to spare its allocations.
    std::vector<int> mark_;  // == token_: a neighbour of the vertex at hand
    int token_ = 0;
    std::vector<std::pair<double, int>> choices_;
};

}  // namespace

Collapsed quadric_collapse(const Positions& p, const std::vector<Triangle>& triangles, int vertices,
                           const CollapseLimits& limits)
{
    Simplifier simplifier(p, triangles, limits);
    simplifier.run(vertices);
    return simplifier.result();
}

}  // namespace lapdeform::detail

#pragma once
// Union–find over vertex indices, for the connected parts of meshes and operators.

#include <cstddef>
#include <numeric>
#include <vector>

namespace lapdeform::detail {

class DisjointSets
{
  public:
    explicit DisjointSets(std::size_t n) : parent_(n) { std::iota(parent_.begin(), parent_.end(), 0); }

    /// The representative of i's set (with path halving).
    int find(int i)
    {
        while (parent_[i] != i)
            i = parent_[i] = parent_[parent_[i]];
        return i;
    }

    void unite(int i, int j) { parent_[find(i)] = find(j); }

  private:
    std::vector<int> parent_;
};

}  // namespace lapdeform::detail

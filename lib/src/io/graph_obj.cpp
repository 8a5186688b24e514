// The volumetric graph as OBJ points and lines, for a viewer to show beside the mesh.

#include "output.h"

#include <lapdeform/volumetric_graph.h>

#include <utility>

namespace lapdeform {

void write_graph_obj(std::ostream& out, const VolumetricGraph& graph, const std::string& name)
{
    io::Output o(out, name);
    const GraphStatistics& s = graph.statistics;
    o.text("# lapdeform volumetric graph: ");
    o.number(static_cast<std::size_t>(graph.points.rows()));
    o.text(" points, ");
    o.number(graph.edges.size());
    o.text(" edges\n");
    int first = 1;
    for (const auto& [kind, count] :
         {std::pair{"surface", s.surface_points}, std::pair{"inner shell", s.inner_points},
          std::pair{"outer shell", s.outer_points}, std::pair{"lattice", s.lattice_points}})
    {
        if (count > 0)
        {
            o.text("# points ");
            o.number(first);
            o.text("..");
            o.number(first + count - 1);
            o.text(": ");
            o.text(kind);
            o.text("\n");
        }
        first += count;
    }
    for (Eigen::Index i = 0; i < graph.points.rows(); ++i)
    {
        o.text("v");
        for (int k = 0; k < 3; ++k)
        {
            o.text(" ");
            o.number(graph.points(i, k));
        }
        o.text("\n");
    }
    for (const auto& e : graph.edges)
    {
        o.text("l ");
        o.number(e[0] + 1);
        o.text(" ");
        o.number(e[1] + 1);
        o.text("\n");
    }
    o.drain();
}

}  // namespace lapdeform

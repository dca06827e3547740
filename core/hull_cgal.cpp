#include <Eigen/Dense>

#include "core/hull_cgal.h"

#include <CGAL/Epick_d.h>
#include <CGAL/Triangulation.h>
#include <CGAL/version.h>

#include <cmath>

#include "core/errors.h"

namespace mavrisk {

const char* cgalVersion() { return CGAL_VERSION_STR; }

CornerHull convexHullOfCorners(const AdmissibleSet& set) {
    using Kernel = CGAL::Epick_d<CGAL::Dimension_tag<4>>;
    using Triangulation = CGAL::Triangulation<Kernel>;
    using Point = Triangulation::Point;

    const Eigen::Index k = set.generators.cols();
    if (k > 16) throw ValidationError("hull", "the corner hull is limited to 16 generators, got " + std::to_string(k));
    CornerHull out;
    std::vector<Point> points;
    points.reserve(std::size_t{1} << k);
    Eigen::Vector4d centroid = Eigen::Vector4d::Zero();
    double scale = 0;
    for (std::size_t mask = 0; mask < (std::size_t{1} << k); ++mask) {
        Eigen::Vector4d c = Eigen::Vector4d::Zero();
        for (Eigen::Index i = 0; i < k; ++i)
            if (mask & (std::size_t{1} << i)) c += set.generators.col(i);
        centroid += c;
        scale = std::max(scale, c.norm());
        points.emplace_back(c.data(), c.data() + 4);
    }
    centroid /= static_cast<double>(points.size());

    Triangulation t(4);
    t.insert(points.begin(), points.end());
    out.dimension = t.current_dimension();
    if (out.dimension < 4) return out;

    for (auto cell = t.full_cells_begin(); cell != t.full_cells_end(); ++cell) {
        if (!t.is_infinite(cell)) continue;
        ++out.simplices;
        Eigen::Vector4d v[4];
        int n = 0;
        for (int i = 0; i <= 4; ++i) {
            const auto vh = cell->vertex(i);
            if (t.is_infinite(vh)) continue;
            const Point& p = vh->point();
            v[n++] = Eigen::Vector4d(p[0], p[1], p[2], p[3]);
        }
        // Normal of the simplex's hyperplane by the generalised cross product of its edges.
        Eigen::Matrix<double, 3, 4> E;
        for (int i = 0; i < 3; ++i) E.row(i) = (v[i + 1] - v[0]).transpose();
        Eigen::Vector4d normal;
        for (int i = 0; i < 4; ++i) {
            Eigen::Matrix3d M;
            for (int c = 0, col = 0; c < 4; ++c)
                if (c != i) M.col(col++) = E.col(c);
            normal[i] = ((i % 2) ? -1.0 : 1.0) * M.determinant();
        }
        const double edgeScale = E.row(0).norm() * E.row(1).norm() * E.row(2).norm();
        if (normal.norm() <= 1e-9 * edgeScale) {  // flat simplex left by rounding (STACK.md)
            ++out.slivers;
            continue;
        }
        normal.normalize();
        if (normal.dot(v[0] - centroid) < 0) normal = -normal;
        const double offset = normal.dot(v[0]);
        bool merged = false;
        for (const Facet& f : out.facets)
            merged = merged ||
                     (f.normal.dot(normal) > 1 - 1e-9 && std::abs(f.offset - offset) <= 1e-9 * std::max(1.0, scale));
        if (!merged) out.facets.push_back({normal, offset});
    }
    return out;
}

}  // namespace mavrisk

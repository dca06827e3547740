#include <Eigen/Dense>

#include "core/analysis/wrench6d.h"

#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <limits>

#include "core/analysis/bvls.h"
#include "core/analysis/zonotope_generators.h"
#include "core/base/errors.h"

namespace mavrisk {

const char* wrenchModelName(WrenchModel model) { return model == WrenchModel::Full6D ? "6d" : "4d"; }

WrenchModel parseWrenchModel(const std::string& value, const std::string& field) {
    if (value == "4d") return WrenchModel::Planar4D;
    if (value == "6d") return WrenchModel::Full6D;
    std::string shown = value.size() > 40 ? value.substr(0, 37) + "..." : value;
    throw ValidationError(field, "must be \"4d\" or \"6d\", got \"" + shown + "\"");
}

const char* wrench6AxisName(int axis) {
    static const char* const names[6] = {"T [N]", "tau_x [N m]", "tau_y [N m]", "tau_z [N m]", "F_x [N]", "F_y [N]"};
    return axis >= 0 && axis < 6 ? names[axis] : "?";
}

Eigen::Matrix<double, 2, Eigen::Dynamic> lateralForceMatrix(const Airframe& airframe) {
    Eigen::Matrix<double, 2, Eigen::Dynamic> L(2, airframe.rotorCount());
    for (int i = 0; i < airframe.rotorCount(); ++i) {
        const Rotor& r = airframe.rotors[i];
        const Eigen::Vector3d a = r.axis.normalized();
        L(0, i) = r.effectiveThrustCoefficient() * a.x();  // thrust along body x
        L(1, i) = r.effectiveThrustCoefficient() * a.y();  // and body y
    }
    return L;
}

ActuationMatrix6 actuationMatrix6(const Airframe& airframe) {
    ActuationMatrix6 A(6, airframe.rotorCount());
    A.topRows<4>() = actuationMatrix(airframe);  // eq. (13): the paper's rows, unchanged
    A.bottomRows<2>() = lateralForceMatrix(airframe);
    return A;
}

Wrench6 hoverWrench6(const Airframe& airframe) {
    Wrench6 u = Wrench6::Zero();
    u.head<4>() = hoverWrench(airframe);
    return u;
}

bool hasTiltedAxes(const Airframe& airframe) {
    for (const Rotor& r : airframe.rotors) {
        const double len = r.axis.norm();
        if (len > 0 && r.axis.head<2>().norm() > 1e-12 * len) return true;
    }
    return false;
}

std::vector<Facet6> AdmissibleSet6::hRepresentation() const {
    std::vector<Facet6> all = facets;
    for (const auto* list : {&equalities, &unactuated})
        for (const Wrench6& e : *list) {
            all.push_back({e, 0.0});
            all.push_back({-e, 0.0});
        }
    return all;
}

double AdmissibleSet6::minimumSlack(const Wrench6& u) const {
    double s = std::numeric_limits<double>::infinity();
    for (const Facet6& f : facets) s = std::min(s, f.offset - f.normal.dot(u));
    for (const Wrench6& e : equalities) s = std::min(s, -std::abs(e.dot(u)));
    return s;
}

bool AdmissibleSet6::contains(const Wrench6& u, double tolerance) const {
    if (minimumSlack(u) < -tolerance) return false;
    for (const Wrench6& e : unactuated)
        if (std::abs(e.dot(u)) > tolerance) return false;
    return true;
}

double AdmissibleSet6::signedDistance(const Wrench6& u) const {
    const double scale = std::max(1.0, u.norm());
    double off = 0;  // component along directions no rotor produces
    for (const Wrench6& e : unactuated) off = std::max(off, std::abs(e.dot(u)));
    if (hasInterior() && off <= 1e-12 * scale) {
        const double slack = minimumSlack(u);
        if (slack >= 0) return slack;
    }
    const Eigen::Index k = generators.cols();
    if (k == 0) return -u.norm();
    const BvlsResult r = solveBoundedLeastSquares(generators, u, Eigen::VectorXd::Zero(k), Eigen::VectorXd::Ones(k));
    return r.residualNorm <= 1e-12 * scale ? 0.0 : -r.residualNorm;
}

namespace {

// Unit normal (up to length) in R^r of the hyperplane spanned by the r-1 columns of V (r x (r-1)), by the
// generalised cross product n_i = (-1)^i det(V without row i); r = 1 gives [1].
Eigen::VectorXd hyperplaneNormal(const Eigen::MatrixXd& V) {
    const Eigen::Index r = V.rows();
    Eigen::VectorXd n = Eigen::VectorXd::Zero(r);
    if (r == 1) {
        n[0] = 1;
        return n;
    }
    Eigen::MatrixXd M(r - 1, r - 1);
    for (Eigen::Index i = 0; i < r; ++i) {
        for (Eigen::Index row = 0, k = 0; row < r; ++row) {
            if (row == i) continue;
            M.row(k++) = V.row(row);
        }
        n[i] = ((i % 2) ? -1.0 : 1.0) * M.determinant();
    }
    return n;
}

struct SpanFacets {
    int rank = 0;
    std::vector<Eigen::VectorXd> equalities;                 // in the coordinates of P
    std::vector<std::pair<Eigen::VectorXd, double>> facets;  // unit normal, offset
};

// The zonotope sum [0,1] p_i of the columns of P (D x g) in R^D: rank, the directions it does not span and
// its facets within its span, by the same enumeration as computeAdmissibleSet (admissible_set.cpp).
SpanFacets zonotopeFacets(const Eigen::MatrixXd& P, const AdmissibleSetSettings& settings) {
    SpanFacets out;
    const Eigen::Index D = P.rows(), g = P.cols();
    if (g == 0) {
        for (Eigen::Index i = 0; i < D; ++i) out.equalities.push_back(Eigen::VectorXd::Unit(D, i));
        return out;
    }
    Eigen::JacobiSVD<Eigen::MatrixXd> svd(P, Eigen::ComputeFullU);
    const Eigen::VectorXd sv = svd.singularValues();
    int r = 0;
    for (Eigen::Index i = 0; i < sv.size(); ++i) r += sv[i] > settings.geometricTolerance * sv[0];
    out.rank = r;
    const Eigen::MatrixXd U = svd.matrixU();
    for (Eigen::Index i = r; i < D; ++i) out.equalities.push_back(U.col(i));
    // Coordinates of the generators in their span (P itself when it is all of R^D).
    const Eigen::MatrixXd S = r == D ? P : Eigen::MatrixXd(U.leftCols(r).transpose() * P);

    std::vector<Eigen::VectorXd> normals;
    auto addNormal = [&](Eigen::VectorXd n, double scale) {
        const double len = n.norm();
        if (len <= settings.geometricTolerance * scale) return;
        n /= len;
        for (const Eigen::VectorXd& other : normals)
            if (std::abs(other.dot(n)) > 1.0 - 1e-12) return;  // parallel: same facet pair
        normals.push_back(n);
    };
    const int k = r - 1;
    if (k == 0) {
        addNormal(hyperplaneNormal(Eigen::MatrixXd::Zero(1, 0)), 0.0);
    } else {
        std::vector<Eigen::Index> idx(static_cast<std::size_t>(k));
        for (int i = 0; i < k; ++i) idx[i] = i;
        Eigen::MatrixXd V(r, k);
        while (true) {
            double scale = 1;
            for (int c = 0; c < k; ++c) {
                V.col(c) = S.col(idx[c]);
                scale *= S.col(idx[c]).norm();
            }
            addNormal(hyperplaneNormal(V), scale);
            int i = k - 1;
            while (i >= 0 && idx[i] == g - k + i) --i;
            if (i < 0) break;
            ++idx[i];
            for (int c = i + 1; c < k; ++c) idx[c] = idx[c - 1] + 1;
        }
    }
    // Support function of the zonotope: h(n) = sum max(0, n . p_i).
    for (const Eigen::VectorXd& nSpan : normals) {
        Eigen::VectorXd n = r == D ? nSpan : Eigen::VectorXd(U.leftCols(r) * nSpan);
        n.normalize();
        const Eigen::RowVectorXd proj = n.transpose() * P;
        out.facets.push_back({n, proj.cwiseMax(0.0).sum()});
        out.facets.push_back({-n, (-proj).cwiseMax(0.0).sum()});
    }
    return out;
}

}  // namespace

AdmissibleSet6 computeAdmissibleSet6(const ActuationMatrix6& A, const Eigen::VectorXd& omegaMaxSquared,
                                     const Eigen::VectorXd& capacity, const AdmissibleSetSettings& settings) {
    const Eigen::Index m = A.cols();
    if (omegaMaxSquared.size() != m || capacity.size() != m)
        throw ValidationError("admissible set", "bounds and capacities must have one entry per rotor");
    AdmissibleSet6 set;

    // The analysed space W: the paper's four axes and the lateral directions the healthy rotors produce.
    const Eigen::MatrixXd healthy = A * omegaMaxSquared.asDiagonal();
    double longestHealthy = 0;
    for (Eigen::Index i = 0; i < m; ++i) longestHealthy = std::max(longestHealthy, healthy.col(i).norm());
    const Eigen::MatrixXd lateral = healthy.bottomRows(2);
    Eigen::JacobiSVD<Eigen::MatrixXd> lsvd(lateral, Eigen::ComputeFullU);
    int lateralRank = 0;
    for (Eigen::Index i = 0; i < lsvd.singularValues().size(); ++i)
        lateralRank += longestHealthy > 0 && lsvd.singularValues()[i] > settings.geometricTolerance * longestHealthy;
    set.basis = Eigen::Matrix<double, 6, Eigen::Dynamic>::Zero(6, 4 + lateralRank);
    for (int i = 0; i < 4; ++i) set.basis(i, i) = 1;
    if (lateralRank == 2) {
        set.basis(4, 4) = set.basis(5, 5) = 1;  // keep the natural axes F_x, F_y
    } else {
        Eigen::Vector2d dir[2] = {lsvd.matrixU().col(0), lsvd.matrixU().col(1)};
        for (Eigen::Vector2d& d : dir)  // a sign that does not depend on the SVD: largest component positive
            if (d[std::abs(d[0]) >= std::abs(d[1]) ? 0 : 1] < 0) d = -d;
        if (lateralRank == 0) dir[0] = Eigen::Vector2d::UnitX(), dir[1] = Eigen::Vector2d::UnitY();
        for (int i = 0; i < 2; ++i) {
            Wrench6 e = Wrench6::Zero();
            e.tail<2>() = dir[i];
            if (i < lateralRank)
                set.basis.col(4 + i) = e;
            else
                set.unactuated.push_back(e);
        }
    }

    // Generators A6_i theta_i omega_max_i^2; failed rotors contribute nothing.
    set.generators = detail::zonotopeGenerators<6>(A, omegaMaxSquared, capacity, settings.zeroGeneratorTolerance,
                                                   set.generatorRotor);

    // Facets in the coordinates of W (for a planar frame the first four rows: the 4-D problem).
    const Eigen::MatrixXd P = set.basis.transpose() * set.generators;
    const SpanFacets span = zonotopeFacets(P, settings);
    set.dimension = span.rank;
    for (const Eigen::VectorXd& e : span.equalities) set.equalities.push_back(set.basis * e);
    for (const auto& [n, offset] : span.facets) set.facets.push_back({set.basis * n, offset});
    return set;
}

AdmissibleSet6 computeAdmissibleSet6(const Airframe& airframe, const Eigen::VectorXd& capacity,
                                     const AdmissibleSetSettings& settings) {
    return computeAdmissibleSet6(actuationMatrix6(airframe), airframe.omegaMaxSquared(), capacity, settings);
}

}  // namespace mavrisk

#pragma once
// The PD gain-matrix structures of Jagodnik 2010 §2.2: a parameter vector p
// maps to the 6x4 gain matrix G of eq. (3) (rows: Table-2 muscles; columns:
// phi1, phi2, phi1dot, phi2dot).
//   full24   every entry free
//   mono16   monoarticular muscles get no gain on the joint they do not cross
//   shared2  as mono16, one angle gain Kp and one velocity gain Kd shared by
//            all muscle-joint pairs: G(m, j) = -sign(d_mj) Kp,
//            G(m, 2 + j) = -sign(d_mj) Kd, d_mj = moment arm of muscle m at
//            joint j (Table 2). With Kp, Kd > 0 a muscle is stimulated when
//            the joint it flexes (d > 0) is short of its target or moving
//            away from it -- the sign convention the paper leaves implicit.
//   p_only1  the P-only controller of the Discussion: shared2 with Kd = 0.
//   pid3     the PID controller of the Discussion: shared2 plus one shared
//            integral gain Ki on the angle-error integral e_j = int(phi_j -
//            target_j) dt, with the same signs: G(m, 4 + j) = -sign(d_mj) Ki.
//            Its G has two more columns (6x6: phi, phidot, e); run_trial()
//            hands them to PDController as integral gains.
#include <string>
#include <vector>

#include <Eigen/Core>

namespace fesarm {

enum class GainStructure { full24, mono16, shared2, p_only1, pid3 };

GainStructure gain_structure_from_string(const std::string& name);  // "24", "16", "2", "p1", "pid"
std::string to_string(GainStructure s);                              // "24", "16", "2", "p1", "pid"
int parameter_count(GainStructure s);

// G from p (size parameter_count); 6x4, or 6x6 for pid3. Throws
// std::invalid_argument on size.
Eigen::MatrixXd gain_matrix(GainStructure s, const Eigen::VectorXd& p);
// p from a G that has the structure (inverse of gain_matrix; for shared2 the
// mean over the entries; pid3 takes Ki from columns 4-5 if G has them, else
// Ki = 0). Used to start one structure from another's optimum.
Eigen::VectorXd parameters_from_gains(GainStructure s, const Eigen::MatrixXd& G);
// Human-readable names of the parameters, e.g. "G[biceps][phi1]".
std::vector<std::string> parameter_names(GainStructure s);

}  // namespace fesarm

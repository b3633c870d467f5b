# granroast test case pair_gran_local/move: in.wall for 5000 steps with the floor mesh moving (fix move/mesh
# linear 0.002 0 0.001): the wall velocity at the contact points in the vel columns
atom_style granular
atom_modify map array
boundary f f f
newton off
communicate single vel yes
units si
read_data data.few
neighbor 0.001 bin
neigh_modify delay 0
fix m1 all property/global youngsModulus peratomtype 5e6 1e7
fix m2 all property/global poissonsRatio peratomtype 0.45 0.3
fix m3 all property/global coefficientRestitution peratomtypepair 2 0.6 0.5 0.5 0.7
fix m4 all property/global coefficientFriction peratomtypepair 2 0.5 0.3 0.3 0.4
fix m5 all property/global coefficientRollingFriction peratomtypepair 2 0.2 0.15 0.15 0.25
pair_style gran model hertz tangential history rolling_friction cdt
pair_coeff * *
timestep 2e-5
fix gravi all gravity 9.81 vector 0.0 0.0 -1.0
fix floor all mesh/surface file floor.stl type 2
fix sides all mesh/surface file sides.stl type 1
fix walls all wall/gran model hertz tangential history rolling_friction cdt mesh n_meshes 2 meshes floor sides
fix integr all nve/sphere
fix mv all move/mesh mesh floor linear 0.002 0.0 0.001
group g id 1 2 3 4 6
compute w g wall/gran/local pos vel id force force_normal force_tangential torque history contactArea delta contactPoint
dump d all local 500 dump.ref index c_w[1] c_w[2] c_w[3] c_w[4] c_w[5] c_w[6] c_w[7] c_w[8] c_w[9] c_w[10] c_w[11] c_w[12] c_w[13] c_w[14] c_w[15] c_w[16] c_w[17] c_w[18] c_w[19] c_w[20] c_w[21] c_w[22] c_w[23] c_w[24] c_w[25] c_w[26] c_w[27] c_w[28] c_w[29] c_w[30] c_w[31] c_w[32] c_w[33] c_w[34] c_w[35]
dump_modify d format "%d %.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g"
run 5000

// The granular region of a half (or otherwise) filled rotating drum: the
// circular segment of radius R below a straight free surface at signed
// distance c from the centre (c < 0: less than half full), the surface
// tilted by theta degrees anticlockwise. An unstructured all-quad mesh with
// about n cells along the radius. The curved boundary is the physical curve
// "wall" (grainflow attaches a polar manifold to it), the chord is
// "surface". grainflow's rotating-drum scene runs
//   gmsh -2 -setnumber R .. -setnumber c .. -setnumber theta .. \
//        -setnumber n .. rotating_drum.geo -format msh41 -o drum.msh
// with c found from the fill fraction.
DefineConstant[ R = 0.036, c = 0, theta = 30, n = 6 ];
a = Sqrt(R * R - c * c);
lc = R / n;
Point(1) = {0, 0, 0, lc};
Point(2) = {-a, c, 0, lc};
Point(3) = {a, c, 0, lc};
Point(4) = {0, -R, 0, lc};
Circle(1) = {3, 1, 4};
Circle(2) = {4, 1, 2};
Line(3) = {2, 3};
Curve Loop(1) = {1, 2, 3};
Plane Surface(1) = {1};
Rotate {{0, 0, 1}, {0, 0, 0}, theta * Pi / 180} { Surface{1}; }
Recombine Surface{1};
Mesh.Algorithm = 6;
Mesh.RecombinationAlgorithm = 2;
Mesh.SubdivisionAlgorithm = 1;
Physical Curve("wall") = {1, 2};
Physical Curve("surface") = {3};
Physical Surface("granular") = {1};

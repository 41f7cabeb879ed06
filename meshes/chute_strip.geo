// A strip [0, w] x [0, h] for the chute scenes (inclined and vertical), as a
// quad mesh with the boundary physical names the scenes need:
// bottom (y = 0), top (y = h), left and right (a periodic pair).
// gmsh -2 chute_strip.geo -format msh41 -o chute_strip.msh
h = 0.04;   // depth (inclined chute) or width (vertical chute, then shift)
n = 16;     // cells across
w = h / n;  // one cell wide

Point(1) = {0, 0, 0};
Point(2) = {w, 0, 0};
Point(3) = {w, h, 0};
Point(4) = {0, h, 0};
Line(1) = {1, 2};
Line(2) = {2, 3};
Line(3) = {3, 4};
Line(4) = {4, 1};
Curve Loop(1) = {1, 2, 3, 4};
Plane Surface(1) = {1};
Transfinite Curve{1, 3} = 2;
Transfinite Curve{2, 4} = n + 1;
Transfinite Surface{1};
Recombine Surface{1};

Physical Curve("bottom") = {1};
Physical Curve("right") = {2};
Physical Curve("top") = {3};
Physical Curve("left") = {4};
Physical Surface("granular") = {1};

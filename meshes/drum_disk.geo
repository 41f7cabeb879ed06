// The cross-section of a rotating drum, R = 36 mm (seed 003), as an
// unstructured quad mesh. The curved boundary is the physical curve "wall";
// grainflow attaches a polar manifold to it so that refinement stays on the
// circle.  gmsh -2 drum_disk.geo -format msh41 -o drum_disk.msh
R = 0.036;
lc = R / 3;
Point(1) = {0, 0, 0, lc};
Point(2) = {R, 0, 0, lc};
Point(3) = {0, R, 0, lc};
Point(4) = {-R, 0, 0, lc};
Point(5) = {0, -R, 0, lc};
Circle(1) = {2, 1, 3};
Circle(2) = {3, 1, 4};
Circle(3) = {4, 1, 5};
Circle(4) = {5, 1, 2};
Curve Loop(1) = {1, 2, 3, 4};
Plane Surface(1) = {1};
Recombine Surface{1};
Mesh.Algorithm = 6;          // Frontal-Delaunay triangles, recombined
Mesh.RecombinationAlgorithm = 2;
Mesh.SubdivisionAlgorithm = 1; // all quads
Physical Curve("wall") = {1, 2, 3, 4};
Physical Surface("granular") = {1};

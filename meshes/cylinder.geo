// Unstructured cylinder surface for flexmem (FEM tests on irregular triangles).
// Lateral surface only, axis z, bottom platen ring at z = 0, top ring at z = H,
// optional bands of length E beyond each platen.
// flexmem defines R, H, E, h before this text; the defaults let `gmsh cylinder.geo` run alone.
If (!Exists(R)) R = 0.025; EndIf
If (!Exists(H)) H = 0.098; EndIf
If (!Exists(E)) E = 0; EndIf
If (!Exists(h)) h = 0.003; EndIf

SetFactory("OpenCASCADE");
Circle(1) = {0, 0, 0, R, 0, 2*Pi};
side[] = Extrude {0, 0, H} { Curve{1}; };  // side[0]: top ring, side[1]: surface
Physical Curve("bottom_ring") = {1};
Physical Curve("top_ring") = {side[0]};
If (E > 0)
  below[] = Extrude {0, 0, -E} { Curve{1}; };
  above[] = Extrude {0, 0, E} { Curve{side[0]}; };
  Physical Curve("bottom_end") = {below[0]};
  Physical Curve("top_end") = {above[0]};
  Physical Surface("bottom_band") = {below[1]};
  Physical Surface("top_band") = {above[1]};
  Physical Surface("membrane") = {below[1], side[1], above[1]};
Else
  Physical Curve("bottom_end") = {1};
  Physical Curve("top_end") = {side[0]};
  Physical Surface("membrane") = {side[1]};
EndIf
Mesh.MeshSizeMin = h;
Mesh.MeshSizeMax = h;

/** <module> Spatial abstraction P_s of a semantic map (thesis Def. 4.2, 4.1.1)

P_s abstracts the semantically relevant geometry M_s: an entity's pose
`pose(E, X, Y, Heading)` (metres, degrees counter-clockwise from +x, the direction of its
front normal) and extent `extent(E, Width, Depth)` (width along the front face) are stored
facts of the KB module; the axis-aligned bounding box and the position are derived.
*/
:- module(sandy_spatial,
          [ bounding_box/6,            % +M, ?E, -XMin, -YMin, -XMax, -YMax
            position/4,                % +M, ?E, -X, -Y
            overlaps/3                 % +M, ?A, ?B
          ]).

%! position(+M, ?E, -X, -Y) is nondet.
position(M, E, X, Y) :- M:pose(E, X, Y, _).

%! bounding_box(+M, ?E, -XMin, -YMin, -XMax, -YMax) is nondet.
%  The axis-aligned bounding box of E's footprint: a Width x Depth rectangle centred at its
%  position and rotated by its heading; a point when E has no extent.
bounding_box(M, E, X0, Y0, X1, Y1) :-
    M:pose(E, X, Y, H),
    (   M:extent(E, W, D) -> true ; W = 0, D = 0 ),
    R is H * pi / 180,
    HW is (abs(W * sin(R)) + abs(D * cos(R))) / 2,
    HD is (abs(W * cos(R)) + abs(D * sin(R))) / 2,
    X0 is X - HW, X1 is X + HW,
    Y0 is Y - HD, Y1 is Y + HD.

%! overlaps(+M, ?A, ?B) is nondet.
%  The bounding boxes of two different entities A and B intersect.
overlaps(M, A, B) :-
    bounding_box(M, A, AX0, AY0, AX1, AY1),
    bounding_box(M, B, BX0, BY0, BX1, BY1),
    A \== B,
    AX0 =< BX1, BX0 =< AX1,
    AY0 =< BY1, BY0 =< AY1.

% A PST data file whose second bus has no bus type PST knows (7): `wadc import pst` must
% name the file, the line, the matrix, the row, the column and what it expected.
bus = [ 1 1.03 0 7.0 0 0 0 0 0 1;
        2 1.01 0 0.0 0 7 1 0 0 7];
line = [1 2 0 0.01 0 0 0];
mac_con = [1 1 900 0.2 0.0025 1.8 0.3 0.25 8 0.03 1.7 0.55 0.25 0.4 0.05 6.5 0];

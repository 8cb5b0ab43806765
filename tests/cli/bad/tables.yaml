# Table files: one that does not exist, and bad cells, rows out of order, too few rows,
# a periodic table that does not end on its first value (each located in its CSV file),
# a misspelt interpolation, a periodic flag that is not a boolean.
links:
  - name: thigh
    mass: 7.5
    inertia: 0.145
    com_ratio: 0.433
    rest_length: 0.43
    force:
      phi: {table: {file: tables/no_such_file.csv}}
      psi: {table: {file: tables/cells.csv}}
      axial: {table: {file: tables/order.csv, interpolation: cubik}}
  - name: shank
    mass: 3.49
    inertia: 0.059
    com_ratio: 0.433
    rest_length: 0.43
    length:
      mode: prescribed
      delta: {table: {file: tables/periodic.csv, periodic: true}}
    force:
      phi: {table: {file: tables/short.csv, periodic: yes}}

# What exosim must say (checked by run_exosim.cmake); messages about a CSV file are
# located in it, sorted at the config's line that names the file:
# expect-also-in: bad/tables/cells.csv
# expect-also-in: bad/tables/order.csv
# expect-also-in: bad/tables/periodic.csv
# expect-also-in: bad/tables/short.csv
# expect: bad/tables.yaml:11:27: links[0].force.phi.table.file: cannot read 'bad/tables/no_such_file.csv': No such file or directory
# expect: bad/tables/cells.csv:3:6: links[0].force.psi.table.file: column 2 (value): expected a number, found 'abc'
# expect: bad/tables/cells.csv:4:9: links[0].force.psi.table.file: expected 2 columns (time [s], value) separated by a comma, found 3
# expect: bad/tables/cells.csv:7:6: links[0].force.psi.table.file: column 2 (value): must be a finite number, found nan
# expect: bad/tables/cells.csv:8:1: links[0].force.psi.table.file: expected 2 columns (time [s], value) separated by a comma, found 1
# expect: bad/tables/cells.csv:9:1: links[0].force.psi.table.file: column 1 (time [s]): empty cell; expected a number
# expect: bad/tables/order.csv:3:1: links[0].force.axial.table.file: times must increase strictly: 1 s follows 1 s (line 2)
# expect: bad/tables/order.csv:4:1: links[0].force.axial.table.file: times must increase strictly: 0.5 s follows 1 s (line 2)
# expect: bad/tables.yaml:13:62: links[0].force.axial.table.interpolation: expected linear or cubic, found the string 'cubik'; did you mean 'cubic'?
# expect: bad/tables/periodic.csv:4:3: links[1].length.delta.table.file: a periodic table must end on its first value 0 (line 2), found 0.5
# expect: bad/tables/short.csv:2:1: links[1].force.phi.table.file: a table needs at least 2 rows (time [s], value), found 1
# expect: bad/tables.yaml:23:55: links[1].force.phi.table.periodic: expected true or false, found the string 'yes'
# expect-lines: 12

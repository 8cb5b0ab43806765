# A table written with ';' separators (a spreadsheet's export in a locale with decimal
# commas): one clear error at the first ';' of the first data line, naming the separator,
# not a header taken silently and then "found 1 column" on every line.
links:
  - name: thigh
    mass: 7.5
    inertia: 0.145
    com_ratio: 0.433
    rest_length: 0.43
    force:
      phi: {table: {file: tables/semicolon.csv}}

# expect-also-in: bad/tables/semicolon.csv
# expect: bad/tables/semicolon.csv:2:2: links[0].force.phi.table.file: the table uses ';' as separator; tables are comma-separated (docs/config.md, "Signals")
# expect-lines: 1

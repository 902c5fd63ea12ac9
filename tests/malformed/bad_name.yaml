# expect: name: must be 1..100 letters, digits, '_', '-' or '.' (not starting with '.'; it names files), got '../etc'
name: ../etc

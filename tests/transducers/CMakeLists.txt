# Tests of src/transducers land with the part.

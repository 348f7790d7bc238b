# Tests of src/twin land with the part.

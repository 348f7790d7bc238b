# Tests of src/video land with the part.

# error: {file}:2:16: status.mode: '0998': expected an octal file mode such as 0660
status: {mode: 0998}

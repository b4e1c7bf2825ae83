// placeholder: implementation lands with its issue
